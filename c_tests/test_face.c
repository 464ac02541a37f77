/* Every bxi_face call: building, each validation status with a face that triggers it and a
 * message naming the loop and point, hole fits, NULLs, freed, foreign and mistyped handles.
 * Pass --skip-slow to leave out the million-hole limit test (used under valgrind). */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

static const double plate[] = {0, 0, 100, 0, 100, 50, 0, 50};

/* n points on a circle, counter-clockwise, interleaved u, v. */
static void ring(double cu, double cv, double r, size_t n, double *uv) {
    size_t i;
    for (i = 0; i < n; i++) {
        double t = 2.0 * PI * (double)i / (double)n;
        uv[2 * i] = cu + r * cos(t);
        uv[2 * i + 1] = cv + r * sin(t);
    }
}

/* The plate with two round holes (radius 4 at (25, 25), radius 6 at (75, 25)) and two
 * washer controls whose radius ranges overlap at 4. */
static bxi_face *plate_with_holes(void) {
    bxi_face *face = NULL;
    double h0[12], h1[16];
    size_t index = 99;
    ring(25, 25, 4, 6, h0);
    ring(75, 25, 6, 8, h1);
    CHECK_OK(bxi_face_new(5.0, &face));
    CHECK_OK(bxi_face_set_outer_loop(face, plate, 4));
    CHECK_OK(bxi_face_add_hole(face, h0, 6, &index));
    CHECK(index == 0);
    CHECK_OK(bxi_face_add_hole(face, h1, 8, &index));
    CHECK(index == 1);
    CHECK_OK(bxi_face_add_washer_control(face, 2.0, 4.5, 8, 1, 3.0));
    CHECK_OK(bxi_face_add_washer_control(face, 4.0, 7.0, 12, 1, 4.0));
    return face;
}

/* Validates and checks status, message fragments and location. loop_kind NONE skips the
 * location check. */
static void expect_invalid(bxi_face *face, bxi_status status, const char *msg1,
                           const char *msg2, uint32_t loop_kind, size_t loop_index,
                           size_t point_index) {
    bxi_location loc;
    CHECK_STATUS(bxi_face_validate(face, NULL), status);
    CHECK_MESSAGE("bxi_face_validate");
    CHECK_MESSAGE(msg1);
    if (msg2 != NULL) {
        CHECK_MESSAGE(msg2);
    }
    CHECK_OK(bxi_last_error_location(&loc));
    if (loop_kind != BXI_LOOP_KIND_NONE) {
        CHECK(loc.loop_kind == loop_kind);
        CHECK(loc.loop_index == loop_index);
        CHECK(loc.point_index == point_index);
    }
}

static void test_valid_face_and_fits(void) {
    bxi_face *face = plate_with_holes();
    bxi_hole_fit fit;
    bxi_options *strict = NULL;
    double rect[] = {40, 20, 50, 20, 50, 30, 40, 30};
    size_t index;

    CHECK(bxi_face_hole_count(face) == 2);
    CHECK_OK(bxi_face_set_name(face, "plate \xc3\xa9")); /* UTF-8 is fine */
    CHECK_OK(bxi_face_set_crash_direction(face, 1.0, 0.5));

    /* Fits need a validation after the last change. */
    CHECK_STATUS(bxi_face_hole_fit(face, 0, &fit), BXI_STATUS_NOT_VALIDATED);
    CHECK_MESSAGE("bxi_face_validate");
    CHECK_OK(bxi_face_validate(face, NULL));
    CHECK_OK(bxi_face_hole_fit(face, 0, &fit));
    CHECK(fit.has_fit && fit.circular);
    CHECK(fabs(fit.center_u - 25.0) < 1e-9 && fabs(fit.center_v - 25.0) < 1e-9);
    CHECK(fabs(fit.radius - 4.0) < 1e-9);
    CHECK(fit.max_deviation < 1e-9 && fit.rms_deviation <= fit.max_deviation);
    CHECK(fit.control == 0); /* radius 4 is in both ranges: the first control applies */
    CHECK_OK(bxi_face_hole_fit(face, 1, &fit));
    CHECK(fit.circular && fabs(fit.radius - 6.0) < 1e-9 && fit.control == 1);
    CHECK_STATUS(bxi_face_hole_fit(face, 2, &fit), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_MESSAGE("hole 2");
    CHECK_STATUS(bxi_face_hole_fit(face, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("fit_out");

    /* A rectangular hole is no washer-hole candidate. */
    CHECK_OK(bxi_face_add_hole(face, rect, 4, &index));
    CHECK(index == 2 && bxi_face_hole_count(face) == 3);
    CHECK_STATUS(bxi_face_hole_fit(face, 0, &fit), BXI_STATUS_NOT_VALIDATED);
    CHECK_OK(bxi_face_validate(face, NULL));
    CHECK_OK(bxi_face_hole_fit(face, 2, &fit));
    CHECK(!fit.circular && fit.control == -1);

    bxi_face_free(face);

    /* The options' circle tolerance decides what counts as circular: one point of a radius
     * 6 hole sticks out 0.1 (1.7 %), inside the default 2 % but not a 1 % tolerance. */
    {
        double bumpy[16];
        ring(50, 25, 6, 8, bumpy);
        bumpy[0] += 0.1;
        CHECK_OK(bxi_face_new(5.0, &face));
        CHECK_OK(bxi_face_set_outer_loop(face, plate, 4));
        CHECK_OK(bxi_face_add_hole(face, bumpy, 8, &index));
    }
    CHECK_OK(bxi_face_validate(face, NULL));
    CHECK_OK(bxi_face_hole_fit(face, 0, &fit));
    CHECK(fit.circular && fit.max_deviation > 0.01 && fit.max_deviation < 0.12);
    CHECK_OK(bxi_options_new(&strict));
    CHECK_OK(bxi_options_set_circle_tolerance(strict, 0.01));
    CHECK_OK(bxi_face_validate(face, strict));
    CHECK_OK(bxi_face_hole_fit(face, 0, &fit));
    CHECK(fit.has_fit && !fit.circular && fit.control == -1);
    bxi_options_free(strict);
    bxi_face_free(face);
}

static void test_strided_input(void) {
    /* The host's own node struct, read in place. */
    struct node {
        int id;
        double u, v;
        int flags;
    } nodes[4] = {{1, 0, 0, 0}, {2, 100, 0, 0}, {3, 100, 50, 0}, {4, 0, 50, 0}},
      hole[6];
    bxi_face *face = NULL;
    size_t i, index = 99;
    bxi_hole_fit fit;
    for (i = 0; i < 6; i++) {
        double t = 2.0 * PI * (double)i / 6.0;
        hole[i].id = (int)i;
        hole[i].u = 50 + 5 * cos(t);
        hole[i].v = 25 + 5 * sin(t);
        hole[i].flags = 0;
    }
    CHECK_OK(bxi_face_new(5.0, &face));
    CHECK_OK(bxi_face_set_outer_loop_strided(face, &nodes[0].u, 4, sizeof nodes[0]));
    CHECK_OK(bxi_face_add_hole_strided(face, &hole[0].u, 6, sizeof hole[0], &index));
    CHECK(index == 0);
    CHECK_OK(bxi_face_validate(face, NULL));
    CHECK_OK(bxi_face_hole_fit(face, 0, &fit));
    CHECK(fabs(fit.center_u - 50) < 1e-9 && fabs(fit.radius - 5) < 1e-9);
    /* A stride shorter than a (u, v) pair. */
    CHECK_STATUS(bxi_face_set_outer_loop_strided(face, plate, 4, 8), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("stride");
    CHECK_STATUS(bxi_face_add_hole_strided(face, plate, 4, 15, &index),
                 BXI_STATUS_INVALID_ARGUMENT);
    CHECK(bxi_face_hole_count(face) == 1);
    CHECK_STATUS(bxi_face_set_outer_loop_strided(face, plate, 4, SIZE_MAX / 2),
                 BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("address space");
    CHECK_STATUS(bxi_face_set_outer_loop_strided(face, NULL, 4, 16), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole_strided(face, NULL, 4, 16, &index), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole_strided(face, plate, 4, 16, NULL), BXI_STATUS_NULL_POINTER);
    bxi_face_free(face);
}

static void test_each_validation_status(void) {
    bxi_face *face = NULL;
    double h[16], u[16];
    size_t index;
    static const double bowtie[] = {0, 0, 100, 50, 100, 0, 0, 70};
    static const double line[] = {0, 0, 1, 0, 2, 0};
    static const double cw[] = {0, 0, 0, 50, 100, 50, 100, 0};

    /* Element size: refused when the face is made. */
    CHECK_STATUS(bxi_face_new(0.0, &face), BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK_STATUS(bxi_face_new(NAN, &face), BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK_MESSAGE("NaN");
    CHECK_STATUS(bxi_face_new(INFINITY, &face), BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK(face == NULL);

    /* No outer loop. */
    CHECK_OK(bxi_face_new(1.0, &face));
    expect_invalid(face, BXI_STATUS_MISSING_OUTER_LOOP, "no outer loop", NULL,
                   BXI_LOOP_KIND_NONE, 0, 0);

    /* Too few points on the outer loop, then on a hole. */
    CHECK_OK(bxi_face_set_outer_loop(face, plate, 2));
    expect_invalid(face, BXI_STATUS_TOO_FEW_POINTS, "outer loop has 2 points", NULL,
                   BXI_LOOP_KIND_NONE, 0, 0);
    CHECK_OK(bxi_face_set_outer_loop(face, NULL, 0));
    expect_invalid(face, BXI_STATUS_MISSING_OUTER_LOOP, "no outer loop", NULL,
                   BXI_LOOP_KIND_NONE, 0, 0);
    CHECK_OK(bxi_face_set_outer_loop(face, plate, 4));
    CHECK_OK(bxi_face_validate(face, NULL));
    CHECK_OK(bxi_face_add_hole(face, plate, 2, &index));
    expect_invalid(face, BXI_STATUS_TOO_FEW_POINTS, "hole 0 has 2 points", NULL,
                   BXI_LOOP_KIND_NONE, 0, 0);
    bxi_face_free(face);

    /* Non-finite coordinate: hole 1 point 3. */
    face = plate_with_holes();
    ring(50, 40, 3, 6, h);
    h[7] = NAN;
    CHECK_OK(bxi_face_add_hole(face, h, 6, &index));
    expect_invalid(face, BXI_STATUS_NON_FINITE_COORDINATE, "hole 2 point 3", "non-finite",
                   BXI_LOOP_KIND_HOLE, 2, 3);
    bxi_face_free(face);

    /* Repeated point: hole 2 point 4 repeats point 3. */
    face = plate_with_holes();
    ring(50, 40, 3, 6, h);
    h[8] = h[6];
    h[9] = h[7];
    CHECK_OK(bxi_face_add_hole(face, h, 6, &index));
    expect_invalid(face, BXI_STATUS_REPEATED_POINT, "hole 2 point 4", "repeats",
                   BXI_LOOP_KIND_HOLE, 2, 4);
    bxi_face_free(face);

    /* Zero area. */
    CHECK_OK(bxi_face_new(1.0, &face));
    CHECK_OK(bxi_face_set_outer_loop(face, line, 3));
    expect_invalid(face, BXI_STATUS_ZERO_AREA_LOOP, "outer loop encloses zero area", NULL,
                   BXI_LOOP_KIND_NONE, 0, 0);

    /* Self-intersecting outer loop: segment 0 crosses segment 2. */
    CHECK_OK(bxi_face_set_outer_loop(face, bowtie, 4));
    expect_invalid(face, BXI_STATUS_SELF_INTERSECTING_LOOP, "outer loop intersects itself",
                   "segment", BXI_LOOP_KIND_OUTER, 0, 0);

    /* Clockwise outer loop: refused, not flipped. */
    CHECK_OK(bxi_face_set_outer_loop(face, cw, 4));
    expect_invalid(face, BXI_STATUS_CLOCKWISE_OUTER_LOOP, "clockwise", NULL,
                   BXI_LOOP_KIND_NONE, 0, 0);
    bxi_face_free(face);

    /* A hole outside the outer loop. */
    face = plate_with_holes();
    ring(200, 25, 3, 6, h);
    CHECK_OK(bxi_face_add_hole(face, h, 6, &index));
    expect_invalid(face, BXI_STATUS_HOLE_OUTSIDE, "hole 2", "outside the outer loop",
                   BXI_LOOP_KIND_HOLE, 2, 0);
    bxi_face_free(face);

    /* A hole inside another hole. */
    face = plate_with_holes();
    ring(25, 25, 1, 6, h);
    CHECK_OK(bxi_face_add_hole(face, h, 6, &index));
    expect_invalid(face, BXI_STATUS_HOLE_INSIDE_HOLE, "hole 2 lies inside hole 0", NULL,
                   BXI_LOOP_KIND_NONE, 0, 0);
    bxi_face_free(face);

    /* A hole crossing the outer loop, and one crossing another hole. */
    face = plate_with_holes();
    ring(98, 25, 3, 6, h);
    CHECK_OK(bxi_face_add_hole(face, h, 6, &index));
    expect_invalid(face, BXI_STATUS_LOOPS_INTERSECT, "outer loop segment 1", "hole 2 segment 0",
                   BXI_LOOP_KIND_HOLE, 2, 0);
    bxi_face_free(face);
    face = plate_with_holes();
    ring(29, 25, 2, 6, u);
    CHECK_OK(bxi_face_add_hole(face, u, 6, &index));
    expect_invalid(face, BXI_STATUS_LOOPS_INTERSECT, "hole 0 segment", "hole 2 segment",
                   BXI_LOOP_KIND_HOLE, 2, 2);
    bxi_face_free(face);

    /* Too many points on one loop: refused before the array is read. */
    CHECK_OK(bxi_face_new(1.0, &face));
    CHECK_STATUS(bxi_face_set_outer_loop(face, plate, ((size_t)1 << 24) + 1),
                 BXI_STATUS_TOO_MANY_POINTS);
    CHECK_MESSAGE("outer loop has 16777217 points");
    CHECK_STATUS(bxi_face_add_hole(face, plate, ((size_t)1 << 24) + 1, &index),
                 BXI_STATUS_TOO_MANY_POINTS);
    CHECK_MESSAGE("hole 0 has 16777217 points");
    CHECK(bxi_face_hole_count(face) == 0);

    /* Crash direction. */
    CHECK_STATUS(bxi_face_set_crash_direction(face, 0.0, 0.0), BXI_STATUS_INVALID_CRASH_DIRECTION);
    CHECK_STATUS(bxi_face_set_crash_direction(face, NAN, 1.0), BXI_STATUS_INVALID_CRASH_DIRECTION);
    CHECK_STATUS(bxi_face_set_crash_direction(face, 1.0, INFINITY),
                 BXI_STATUS_INVALID_CRASH_DIRECTION);
    CHECK_MESSAGE("crash direction");

    /* Washer controls: each bad field, named with the control's index. */
    CHECK_OK(bxi_face_add_washer_control(face, 2.0, 4.0, 8, 1, 3.0));
    CHECK_STATUS(bxi_face_add_washer_control(face, 2.0, 4.0, 2, 1, 3.0),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_MESSAGE("washer control 1");
    CHECK_MESSAGE("elements is 2");
    CHECK_STATUS(bxi_face_add_washer_control(face, 2.0, 4.0, 8, 0, 3.0),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_MESSAGE("layers");
    CHECK_STATUS(bxi_face_add_washer_control(face, 2.0, 4.0, 8, 1, 0.0),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_MESSAGE("thickness");
    CHECK_STATUS(bxi_face_add_washer_control(face, 2.0, 4.0, 8, 1, NAN),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_STATUS(bxi_face_add_washer_control(face, 5.0, 4.0, 8, 1, 3.0),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_MESSAGE("radius_min 5 is greater than radius_max 4");
    CHECK_STATUS(bxi_face_add_washer_control(face, NAN, 4.0, 8, 1, 3.0),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_STATUS(bxi_face_add_washer_control(face, -1.0, 4.0, 8, 1, 3.0),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    /* Inclusive range: radius_min == radius_max is a valid control. */
    CHECK_OK(bxi_face_add_washer_control(face, 4.0, 4.0, 8, 1, 3.0));
    CHECK_MESSAGE("washer control 1"); /* the success left the last error alone */
    bxi_face_free(face);
}

static void test_too_many_holes(void) {
    bxi_face *face = NULL;
    size_t i, index = 0;
    static const double tri[] = {1, 1, 2, 1, 1, 2};
    CHECK_OK(bxi_face_new(1.0, &face));
    for (i = 0; i < ((size_t)1 << 20); i++) {
        if (bxi_face_add_hole(face, tri, 3, &index) != BXI_STATUS_OK) {
            CHECK(!"adding hole below the limit failed");
            break;
        }
    }
    CHECK(index == ((size_t)1 << 20) - 1);
    CHECK_STATUS(bxi_face_add_hole(face, tri, 3, &index), BXI_STATUS_TOO_MANY_HOLES);
    CHECK_MESSAGE("too many holes");
    CHECK(bxi_face_hole_count(face) == ((size_t)1 << 20));
    bxi_face_free(face);
}

static void test_nulls_and_bad_handles(void) {
    bxi_face *face = NULL, *freed = NULL;
    bxi_options *options = NULL;
    bxi_hole_fit fit;
    size_t index = 77;
    int local = 0;
    bxi_face *foreign = (bxi_face *)(void *)&local;
    bxi_face *mistyped;

    CHECK_STATUS(bxi_face_new(1.0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("face_out");

    CHECK_OK(bxi_face_new(1.0, &face));
    CHECK_STATUS(bxi_face_set_outer_loop(face, NULL, 4), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("uv is NULL");
    CHECK_STATUS(bxi_face_add_hole(face, NULL, 3, &index), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole(face, plate, 4, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("hole_index_out");
    CHECK(bxi_face_hole_count(face) == 0 && index == 77);
    CHECK_STATUS(bxi_face_set_name(face, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_name(face, "bad \xff utf-8"), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("UTF-8");

    /* NULL face in every call. */
    CHECK_STATUS(bxi_face_set_name(NULL, "x"), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("face is NULL");
    CHECK_STATUS(bxi_face_set_outer_loop(NULL, plate, 4), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_outer_loop_strided(NULL, plate, 4, 16), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole(NULL, plate, 4, &index), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole_strided(NULL, plate, 4, 16, &index), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_washer_control(NULL, 1, 2, 8, 1, 1), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_crash_direction(NULL, 1, 0), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_validate(NULL, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_hole_fit(NULL, 0, &fit), BXI_STATUS_NULL_POINTER);
    CHECK(bxi_face_hole_count(NULL) == 0);
    CHECK_MESSAGE("bxi_face_hole_count: face is NULL");
    bxi_face_free(NULL); /* no-op */

    /* A freed face in every call. */
    CHECK_OK(bxi_face_new(1.0, &freed));
    CHECK_OK(bxi_face_set_outer_loop(freed, plate, 4));
    bxi_face_free(freed);
    CHECK_STATUS(bxi_face_set_name(freed, "x"), BXI_STATUS_INVALID_HANDLE);
    CHECK_MESSAGE("not a live bxi_face");
    CHECK_STATUS(bxi_face_set_outer_loop(freed, plate, 4), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_face_set_outer_loop_strided(freed, plate, 4, 16), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_face_add_hole(freed, plate, 4, &index), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_face_add_hole_strided(freed, plate, 4, 16, &index),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_face_add_washer_control(freed, 1, 2, 8, 1, 1), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_face_set_crash_direction(freed, 1, 0), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_face_validate(freed, NULL), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_face_hole_fit(freed, 0, &fit), BXI_STATUS_INVALID_HANDLE);
    CHECK(bxi_face_hole_count(freed) == 0);
    CHECK_MESSAGE("not a live bxi_face");
    bxi_face_free(freed); /* double free: refused, no crash */
    CHECK_MESSAGE("bxi_face_free");
    CHECK_MESSAGE("already freed");

    /* A pointer boximprint never made, and a handle of another type. */
    CHECK_STATUS(bxi_face_validate(foreign, NULL), BXI_STATUS_INVALID_HANDLE);
    bxi_face_free(foreign);
    CHECK_MESSAGE("not a live bxi_face");
    CHECK(local == 0);
    CHECK_OK(bxi_options_new(&options));
    mistyped = (bxi_face *)(void *)options;
    CHECK_STATUS(bxi_face_set_outer_loop(mistyped, plate, 4), BXI_STATUS_INVALID_HANDLE);
    CHECK_MESSAGE("is a bxi_options, not a bxi_face");
    bxi_face_free(mistyped); /* refused: the options survive */
    CHECK_OK(bxi_options_set_area_factor(options, 2.0));
    /* Options given where options go: a freed one is refused, a live one works. */
    CHECK_OK(bxi_face_set_outer_loop(face, plate, 4));
    CHECK_OK(bxi_face_validate(face, options));
    bxi_options_free(options);
    CHECK_STATUS(bxi_face_validate(face, options), BXI_STATUS_INVALID_HANDLE);
    CHECK_MESSAGE("not a live bxi_options");
    CHECK_STATUS(bxi_face_validate(face, (const bxi_options *)(const void *)face),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_MESSAGE("is a bxi_face, not a bxi_options");
    bxi_face_free(face);
}

int main(int argc, char **argv) {
    int skip_slow = argc > 1 && strcmp(argv[1], "--skip-slow") == 0;
    test_valid_face_and_fits();
    test_strided_input();
    test_each_validation_status();
    if (!skip_slow) {
        test_too_many_holes();
    }
    test_nulls_and_bad_handles();
    return check_report("test_face");
}
