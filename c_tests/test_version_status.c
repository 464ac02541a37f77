/* Version calls against the header's constants, and bxi_status_str for every code. */
#include "boximprint.h"

#include "check.h"

#include <stdio.h>
#include <string.h>

int main(void) {
    char expected[64];
    static const uint32_t codes[] = {
        BXI_STATUS_OK, BXI_STATUS_NULL_POINTER, BXI_STATUS_BUFFER_TOO_SMALL,
        BXI_STATUS_INVALID_HANDLE, BXI_STATUS_INVALID_ARGUMENT, BXI_STATUS_INDEX_OUT_OF_RANGE,
        BXI_STATUS_NOT_VALIDATED, BXI_STATUS_INVALID_ELEMENT_SIZE,
        BXI_STATUS_MISSING_OUTER_LOOP, BXI_STATUS_INVALID_CRASH_DIRECTION,
        BXI_STATUS_INVALID_WASHER_CONTROL, BXI_STATUS_TOO_FEW_POINTS,
        BXI_STATUS_TOO_MANY_POINTS, BXI_STATUS_NON_FINITE_COORDINATE,
        BXI_STATUS_REPEATED_POINT, BXI_STATUS_ZERO_AREA_LOOP,
        BXI_STATUS_SELF_INTERSECTING_LOOP, BXI_STATUS_CLOCKWISE_OUTER_LOOP,
        BXI_STATUS_HOLE_OUTSIDE, BXI_STATUS_HOLE_INSIDE_HOLE, BXI_STATUS_LOOPS_INTERSECT,
        BXI_STATUS_TOO_MANY_HOLES, BXI_STATUS_INVALID_SURFACE, BXI_STATUS_INVALID_ELEMENT,
        BXI_STATUS_NON_FINITE_NODE, BXI_STATUS_INVALID_OPTION, BXI_STATUS_NOT_IMPLEMENTED,
        BXI_STATUS_MESHING_FAILED, BXI_STATUS_INVALID_TEMPLATE, BXI_STATUS_CANCELLED,
        BXI_STATUS_PANIC, BXI_STATUS_INTERNAL, BXI_STATUS_PARSE, BXI_STATUS_IO};
    size_t i, j;

    CHECK(bxi_version_number() == BXI_VERSION_NUMBER);
    CHECK(bxi_version_number() ==
          ((BXI_VERSION_MAJOR << 16) | (BXI_VERSION_MINOR << 8) | BXI_VERSION_PATCH));
    snprintf(expected, sizeof expected, "%d.%d.%d", BXI_VERSION_MAJOR, BXI_VERSION_MINOR,
             BXI_VERSION_PATCH);
    CHECK(bxi_version() != NULL);
    CHECK(strcmp(bxi_version(), expected) == 0);

    /* Every code has its own description; unknown codes have one too. */
    for (i = 0; i < sizeof codes / sizeof codes[0]; i++) {
        const char *s = bxi_status_str(codes[i]);
        CHECK(s != NULL && s[0] != '\0');
        CHECK(strcmp(s, "unknown status") != 0);
        for (j = 0; j < i; j++) {
            CHECK(strcmp(s, bxi_status_str(codes[j])) != 0);
        }
    }
    CHECK(strcmp(bxi_status_str(BXI_STATUS_OK), "ok") == 0);
    CHECK(strcmp(bxi_status_str(7), "unknown status") == 0);
    CHECK(strcmp(bxi_status_str(UINT32_MAX), "unknown status") == 0);
    return check_report("test_version_status");
}
