/* bxi_last_error_message and bxi_last_error_location: sizes, short buffers, NULLs, and
 * that neither query replaces the error it reports. */
#include "boximprint.h"

#include "check.h"

#include <string.h>

int main(void) {
    char buf[512];
    size_t needed = 12345;
    bxi_location loc;
    bxi_face *face = NULL;
    size_t len;

    /* No error yet: an empty message needing 1 byte, and no location. */
    CHECK_OK(bxi_last_error_message(buf, sizeof buf, &needed));
    CHECK(needed == 1 && buf[0] == '\0');
    CHECK_OK(bxi_last_error_location(&loc));
    CHECK(loc.loop_kind == BXI_LOOP_KIND_NONE);

    /* Make an error with a message to read back. */
    CHECK_STATUS(bxi_face_new(-1.0, &face), BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK(face == NULL);
    CHECK_OK(bxi_last_error_message(buf, sizeof buf, &needed));
    len = strlen(buf);
    CHECK(needed == len + 1);
    CHECK(strstr(buf, "bxi_face_new") != NULL);
    CHECK(strstr(buf, "element size") != NULL);
    CHECK(strstr(buf, "-1") != NULL);

    /* Short buffers of length 0 and 1 and needed - 1: error, nothing written, size told. */
    memset(buf, '#', sizeof buf);
    needed = 0;
    CHECK_STATUS(bxi_last_error_message(buf, 0, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(needed == len + 1);
    CHECK_STATUS(bxi_last_error_message(buf, 1, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(buf[0] == '#');
    CHECK_STATUS(bxi_last_error_message(buf, len, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(buf[0] == '#' && buf[len - 1] == '#');
    CHECK_STATUS(bxi_last_error_message(NULL, 0, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(needed == len + 1);

    /* NULL pointers. */
    CHECK_STATUS(bxi_last_error_message(buf, sizeof buf, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_last_error_message(NULL, sizeof buf, &needed), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_last_error_location(NULL), BXI_STATUS_NULL_POINTER);

    /* The failed queries above did not replace the original message. */
    CHECK_OK(bxi_last_error_message(buf, len + 1, &needed));
    CHECK(strstr(buf, "bxi_face_new") != NULL);

    /* A located error: a repeated point of the outer loop. */
    {
        static const double uv[] = {0, 0, 10, 0, 10, 0, 10, 10, 0, 10};
        CHECK_OK(bxi_face_new(1.0, &face));
        CHECK_OK(bxi_face_set_outer_loop(face, uv, 5));
        CHECK_STATUS(bxi_face_validate(face, NULL), BXI_STATUS_REPEATED_POINT);
        CHECK_MESSAGE("outer loop point 2");
        CHECK_OK(bxi_last_error_location(&loc));
        CHECK(loc.loop_kind == BXI_LOOP_KIND_OUTER);
        CHECK(loc.loop_index == 0 && loc.point_index == 2);
        /* A successful call leaves the last error alone. */
        CHECK_OK(bxi_face_set_crash_direction(face, 1.0, 0.0));
        CHECK_MESSAGE("outer loop point 2");
        /* An error without a location clears the location. */
        CHECK_STATUS(bxi_face_set_crash_direction(face, 0.0, 0.0),
                     BXI_STATUS_INVALID_CRASH_DIRECTION);
        CHECK_OK(bxi_last_error_location(&loc));
        CHECK(loc.loop_kind == BXI_LOOP_KIND_NONE);
        bxi_face_free(face);
    }
    return check_report("test_last_error");
}
