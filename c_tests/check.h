/* Minimal test support for the C tests: each CHECK prints where it failed and the library's
 * last error, and the program's exit status is the number of failed checks. */
#ifndef BXI_C_TESTS_CHECK_H
#define BXI_C_TESTS_CHECK_H

#include "boximprint.h"

#include <stdio.h>
#include <string.h>

static int check_failures = 0;

/* The last error message, or "" when it cannot be read. */
static const char *last_message(void) {
    static char buf[1024];
    size_t needed = 0;
    if (bxi_last_error_message(buf, sizeof buf, &needed) != BXI_STATUS_OK) {
        buf[0] = '\0';
    }
    return buf;
}

#define CHECK(cond)                                                                   \
    do {                                                                              \
        if (!(cond)) {                                                                \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n  last error: %s\n", __FILE__, \
                    __LINE__, #cond, last_message());                                 \
            check_failures++;                                                         \
        }                                                                             \
    } while (0)

/* Runs a call and compares its status with the expected one. */
#define CHECK_STATUS(call, expected)                                                      \
    do {                                                                                  \
        bxi_status check_got_ = (call);                                                   \
        if (check_got_ != (bxi_status)(expected)) {                                       \
            fprintf(stderr, "%s:%d: %s\n  returned %u (%s), expected %u (%s)\n"           \
                            "  last error: %s\n",                                         \
                    __FILE__, __LINE__, #call, (unsigned)check_got_,                      \
                    bxi_status_str(check_got_), (unsigned)(expected),                     \
                    bxi_status_str(expected), last_message());                            \
            check_failures++;                                                             \
        }                                                                                 \
    } while (0)

#define CHECK_OK(call) CHECK_STATUS(call, BXI_STATUS_OK)

/* The last error message contains `needle`. */
#define CHECK_MESSAGE(needle)                                                             \
    do {                                                                                  \
        const char *check_msg_ = last_message();                                          \
        if (strstr(check_msg_, (needle)) == NULL) {                                       \
            fprintf(stderr, "%s:%d: last error \"%s\" does not contain \"%s\"\n",         \
                    __FILE__, __LINE__, check_msg_, (needle));                            \
            check_failures++;                                                             \
        }                                                                                 \
    } while (0)

static int check_report(const char *name) {
    if (check_failures == 0) {
        printf("%s: all checks passed\n", name);
    } else {
        fprintf(stderr, "%s: %d check(s) failed\n", name, check_failures);
    }
    return check_failures == 0 ? 0 : 1;
}

#endif
