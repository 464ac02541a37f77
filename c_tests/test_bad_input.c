/* The C side of the bad-input catalogue (docs/limits.md): every validation status through
 * bxi_face_validate and bxi_mesh_face, NULL for every pointer argument, buffers of length
 * 0 and 1, handles used after free, and the per-slot errors of a batch in which some faces
 * fail. Each case checks its status and a piece of the
 * last error message; nothing may crash (this program also runs under memcheck). */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#define PI 3.14159265358979323846
/* A buffer length no result needs: a NULL buffer is then refused as NULL, not as short. */
#define BIG ((size_t)1 << 30)

/* The good face every case spoils one thing of: a 100 x 50 plate at Eg 5 with a bolt hole
 * of radius 4 at (50, 25) and the washer control that covers it. */
static double plate_uv[2 * 40];
static double hole_uv[2 * 12];

static void make_geometry(void) {
    size_t n = 0, i;
    for (i = 0; i < 10; i++) { plate_uv[2 * n] = 10.0 * i; plate_uv[2 * n++ + 1] = 0.0; }
    for (i = 0; i < 10; i++) { plate_uv[2 * n] = 100.0; plate_uv[2 * n++ + 1] = 5.0 * i; }
    for (i = 0; i < 10; i++) { plate_uv[2 * n] = 100.0 - 10.0 * i; plate_uv[2 * n++ + 1] = 50.0; }
    for (i = 0; i < 10; i++) { plate_uv[2 * n] = 0.0; plate_uv[2 * n++ + 1] = 50.0 - 5.0 * i; }
    for (i = 0; i < 12; i++) {
        hole_uv[2 * i] = 50.0 + 4.0 * cos(i * PI / 6.0);
        hole_uv[2 * i + 1] = 25.0 + 4.0 * sin(i * PI / 6.0);
    }
}

/* A face case: what to change in the good face, the status validation must give and a
 * piece of its message. `outer`/`hole` replace the plate's loops when not NULL. */
typedef struct {
    const char *name;
    double element_size;
    const double *outer;
    size_t outer_count;
    const double *hole;
    size_t hole_count;
    int second_hole; /* also add the plate's own hole again, 2 units to the right */
    bxi_status expected;
    const char *needle;
} face_case;

static const double two_points[] = {0, 0, 10, 0};
static const double collinear[] = {0, 0, 5, 5, 10, 10};
static const double bowtie[] = {0, 0, 100, 50, 100, 0, 0, 60};
static const double clockwise[] = {0, 0, 0, 50, 100, 50, 100, 0};
static const double repeated[] = {0, 0, 100, 0, 100, 0, 100, 50, 0, 50};
static const double outside[] = {200, 20, 210, 20, 210, 30};
static const double touching[] = {50, 0, 55, 10, 45, 10};
static const double crossing[] = {95, 20, 105, 20, 105, 30, 95, 30};
static const double nan_point[] = {0, 0, 100, 0, NAN, 50, 0, 50};
static const double inf_point[] = {0, 0, 100, 0, 100, INFINITY, 0, 50};
static const double inner_hole[] = {49, 24, 51, 24, 51, 26, 49, 26};

/* A plate face from `outer` (n points) with the bolt hole and its washer control. */
static bxi_face *plate_face(const double *outer, size_t n) {
    bxi_face *f = NULL;
    size_t h;
    CHECK_OK(bxi_face_new(5.0, &f));
    CHECK_OK(bxi_face_set_outer_loop(f, outer, n));
    CHECK_OK(bxi_face_add_hole(f, hole_uv, 12, &h));
    CHECK_OK(bxi_face_add_washer_control(f, 2.0, 6.0, 8, 1, 2.5));
    return f;
}

/* The message of slot k of the last batch, or "" when it cannot be read. */
static const char *slot_message(size_t k) {
    static char buf[1024];
    size_t needed = 0;
    if (bxi_last_batch_error_message(k, buf, sizeof buf, &needed) != BXI_STATUS_OK) {
        strcpy(buf, "(unreadable)");
    }
    return buf;
}

/* ---- a batch of 6 faces, 3 failing: each failed slot has its own status, message and
 * location, the one bxi_mesh_face gives for that face alone -------------------------------- */
static void batch_slots(void) {
    enum { N = 6 };
    bxi_face *faces[N];
    bxi_mesh *meshes[N];
    bxi_status statuses[N];
    const bxi_status expected[N] = {BXI_STATUS_OK, BXI_STATUS_CLOCKWISE_OUTER_LOOP,
                                    BXI_STATUS_OK, BXI_STATUS_NON_FINITE_COORDINATE,
                                    BXI_STATUS_INVALID_HANDLE, BXI_STATUS_OK};
    char alone[N][1024];
    bxi_location loc, alone_loc[N];
    char small[4] = {'#', '#', '#', '#'};
    size_t k, needed = 0;

    faces[0] = plate_face(plate_uv, 40);
    faces[1] = plate_face(clockwise, 4);
    faces[2] = plate_face(plate_uv, 40);
    faces[3] = plate_face(nan_point, 4);
    CHECK_OK(bxi_face_new(5.0, &faces[4]));
    bxi_face_free(faces[4]); /* a freed handle fails its own slot only */
    faces[5] = plate_face(plate_uv, 40);

    /* Each face alone: its status, message (after the function name) and location. */
    for (k = 0; k < N; k++) {
        bxi_mesh *m = NULL;
        const char *msg;
        CHECK_STATUS(bxi_mesh_face(faces[k], NULL, &m), expected[k]);
        bxi_mesh_free(m);
        msg = expected[k] == BXI_STATUS_OK ? "" : strchr(last_message(), ':');
        strcpy(alone[k], msg ? msg : "(no message)");
        alone_loc[k].loop_kind = BXI_LOOP_KIND_NONE;
        if (expected[k] != BXI_STATUS_OK) {
            CHECK_OK(bxi_last_error_location(&alone_loc[k]));
        }
    }

    CHECK_STATUS(bxi_mesh_faces((const bxi_face *const *)faces, N, NULL, 2, NULL, NULL, meshes,
                                statuses),
                 BXI_STATUS_SOME_FACES_FAILED);
    CHECK_MESSAGE("bxi_mesh_faces: 3 of 6 faces failed; the first, faces[1]: ");
    for (k = 0; k < N; k++) {
        const char *msg = slot_message(k);
        CHECK(statuses[k] == expected[k]);
        CHECK((meshes[k] != NULL) == (expected[k] == BXI_STATUS_OK));
        if (expected[k] == BXI_STATUS_OK) {
            CHECK(strcmp(msg, "") == 0);
        } else if (k != 4) {
            /* "bxi_mesh_faces: <what bxi_mesh_face said after its name>"; the freed handle's
             * message names it faces[4] where bxi_mesh_face names it face. */
            CHECK(strncmp(msg, "bxi_mesh_faces", 14) == 0 && strcmp(msg + 14, alone[k]) == 0);
        }
        if (check_failures) {
            fprintf(stderr, "  slot %u: \"%s\", alone \"%s\"\n", (unsigned)k, msg, alone[k]);
        }
        CHECK_OK(bxi_last_batch_error_location(k, &loc));
        CHECK(loc.loop_kind == alone_loc[k].loop_kind);
        if (loc.loop_kind != BXI_LOOP_KIND_NONE) {
            CHECK(loc.loop_index == alone_loc[k].loop_index &&
                  loc.point_index == alone_loc[k].point_index);
        }
        bxi_mesh_free(meshes[k]);
    }
    CHECK(strstr(slot_message(1), "clockwise") != NULL);
    CHECK(strstr(slot_message(3), "outer loop point 2 has a non-finite coordinate") != NULL);
    CHECK(strstr(slot_message(4), "faces[4]") != NULL);
    CHECK_OK(bxi_last_batch_error_location(3, &loc));
    CHECK(loc.loop_kind == BXI_LOOP_KIND_OUTER && loc.point_index == 2);

    /* The queries: size asked with buf_len 0, a short buffer writes nothing, a slot past
     * the batch, NULL outputs; none of them changes the last error. */
    CHECK_STATUS(bxi_last_batch_error_message(1, NULL, 0, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(needed == strlen(slot_message(1)) + 1);
    CHECK_STATUS(bxi_last_batch_error_message(1, small, 4, &needed),
                 BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(small[0] == '#' && small[3] == '#');
    CHECK_STATUS(bxi_last_batch_error_message(0, small, 1, &needed), BXI_STATUS_OK);
    CHECK(small[0] == '\0' && needed == 1);
    CHECK_STATUS(bxi_last_batch_error_message(N, small, 4, &needed),
                 BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_last_batch_error_message(1, small, 4, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_last_batch_error_location(N, &loc), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_last_batch_error_location(1, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("bxi_mesh_faces: 3 of 6 faces failed; the first, faces[1]: ");

    /* A batch that fills nothing leaves no slots to read; a clean batch only empty ones. */
    CHECK_STATUS(bxi_mesh_faces((const bxi_face *const *)faces, N, NULL, 0, NULL, NULL, NULL,
                                statuses),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_last_batch_error_location(0, &loc), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_OK(bxi_mesh_faces((const bxi_face *const *)&faces[5], 1, NULL, 1, NULL, NULL, meshes,
                            statuses));
    CHECK(strcmp(slot_message(0), "") == 0);
    CHECK_STATUS(bxi_last_batch_error_location(1, &loc), BXI_STATUS_INDEX_OUT_OF_RANGE);
    bxi_mesh_free(meshes[0]);

    for (k = 0; k < N; k++) {
        if (k != 4) {
            bxi_face_free(faces[k]);
        }
    }
}

int main(int argc, char **argv) {
    const face_case cases[] = {
        {"outer loop of 2 points", 5.0, two_points, 2, NULL, 0, 0, BXI_STATUS_TOO_FEW_POINTS,
         "outer loop has 2 points"},
        {"hole of 2 points", 5.0, NULL, 0, two_points, 2, 0, BXI_STATUS_TOO_FEW_POINTS,
         "hole 0 has 2 points"},
        {"NaN coordinate", 5.0, nan_point, 4, NULL, 0, 0, BXI_STATUS_NON_FINITE_COORDINATE,
         "outer loop point 2 has a non-finite coordinate (NaN, 50)"},
        {"infinite coordinate in a hole", 5.0, NULL, 0, inf_point, 4, 0,
         BXI_STATUS_NON_FINITE_COORDINATE, "hole 0 point 2"},
        {"repeated point", 5.0, repeated, 5, NULL, 0, 0, BXI_STATUS_REPEATED_POINT,
         "outer loop point 2 repeats"},
        {"collinear outer loop", 5.0, collinear, 3, NULL, 0, 0, BXI_STATUS_ZERO_AREA_LOOP,
         "zero area"},
        {"bow-tie outer loop", 5.0, bowtie, 4, NULL, 0, 0, BXI_STATUS_SELF_INTERSECTING_LOOP,
         "outer loop intersects itself"},
        {"clockwise outer loop", 5.0, clockwise, 4, NULL, 0, 0, BXI_STATUS_CLOCKWISE_OUTER_LOOP,
         "clockwise"},
        {"hole outside", 5.0, NULL, 0, outside, 3, 0, BXI_STATUS_HOLE_OUTSIDE,
         "hole 0 (point 0 at (200, 20)) lies outside"},
        {"hole touching the outer loop at one point", 5.0, NULL, 0, touching, 3, 0,
         BXI_STATUS_LOOPS_INTERSECT, "meets hole 0"},
        {"hole crossing the outer loop", 5.0, NULL, 0, crossing, 4, 0,
         BXI_STATUS_LOOPS_INTERSECT, "meets hole 0"},
        {"hole equal to the outer loop", 5.0, NULL, 0, plate_uv, 40, 0,
         BXI_STATUS_LOOPS_INTERSECT, "meets hole 0"},
        {"two holes crossing", 5.0, NULL, 0, NULL, 0, 1, BXI_STATUS_LOOPS_INTERSECT,
         "hole 0 segment"},
        {"hole inside a hole", 5.0, NULL, 0, inner_hole, 4, 2, BXI_STATUS_HOLE_INSIDE_HOLE,
         "hole 0 lies inside hole 1"},
    };
    const size_t n_cases = sizeof cases / sizeof cases[0];
    size_t k, h, written = 99, needed;
    bxi_face *face = NULL, *freed = NULL;
    bxi_mesh *mesh = NULL, *freed_mesh = NULL;
    bxi_options *options = NULL, *freed_options = NULL;
    bxi_quality *quality = NULL, *freed_quality = NULL;
    bxi_hole_fit fit;
    bxi_hole_report report;
    bxi_mesh_figures figures;
    bxi_criterion_stats stats;
    bxi_zone_info zone;
    bxi_location loc;
    double dbuf[4] = {-1, -1, -1, -1};
    uint32_t ubuf[4] = {7, 7, 7, 7};
    size_t sbuf[2] = {7, 7};
    char cbuf[2] = {'#', '#'};
    (void)argc;
    (void)argv;
    make_geometry();

    /* ---- every validation status, through bxi_face_validate and bxi_mesh_face ------------ */
    for (k = 0; k < n_cases; k++) {
        const face_case *c = &cases[k];
        CHECK_OK(bxi_face_new(c->element_size, &face));
        CHECK_OK(bxi_face_set_outer_loop(face, c->outer ? c->outer : plate_uv,
                                         c->outer ? c->outer_count : 40));
        if (c->second_hole == 2) {
            CHECK_OK(bxi_face_add_hole(face, c->hole, c->hole_count, &h));
            CHECK_OK(bxi_face_add_hole(face, hole_uv, 12, &h));
        } else {
            CHECK_OK(bxi_face_add_hole(face, c->hole ? c->hole : hole_uv,
                                       c->hole ? c->hole_count : 12, &h));
        }
        if (c->second_hole == 1) {
            double moved[2 * 12];
            size_t i;
            for (i = 0; i < 12; i++) {
                moved[2 * i] = hole_uv[2 * i] + 2.0;
                moved[2 * i + 1] = hole_uv[2 * i + 1];
            }
            CHECK_OK(bxi_face_add_hole(face, moved, 12, &h));
        }
        CHECK_OK(bxi_face_add_washer_control(face, 2.0, 6.0, 8, 1, 2.5));
        CHECK_STATUS(bxi_face_validate(face, NULL), c->expected);
        CHECK_MESSAGE("bxi_face_validate");
        CHECK_MESSAGE(c->needle);
        mesh = NULL;
        CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), c->expected);
        CHECK(mesh == NULL);
        CHECK_MESSAGE("bxi_mesh_face");
        CHECK_MESSAGE(c->needle);
        if (check_failures) {
            fprintf(stderr, "  in case \"%s\"\n", c->name);
        }
        bxi_face_free(face);
        face = NULL;
    }

    /* Statuses set before validation. */
    CHECK_STATUS(bxi_face_new(0.0, &face), BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK_STATUS(bxi_face_new(NAN, &face), BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK_MESSAGE("NaN");
    CHECK_STATUS(bxi_face_new(-INFINITY, &face), BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK(face == NULL);
    CHECK_OK(bxi_face_new(5.0, &face));
    CHECK_STATUS(bxi_face_validate(face, NULL), BXI_STATUS_MISSING_OUTER_LOOP);
    CHECK_MESSAGE("no outer loop");
    CHECK_STATUS(bxi_face_set_crash_direction(face, 0.0, 0.0), BXI_STATUS_INVALID_CRASH_DIRECTION);
    CHECK_STATUS(bxi_face_set_crash_direction(face, NAN, 1.0), BXI_STATUS_INVALID_CRASH_DIRECTION);
    CHECK_STATUS(bxi_face_add_washer_control(face, 7.0, 6.0, 8, 1, 2.5),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_MESSAGE("radius_min 7 is greater than radius_max 6");
    CHECK_STATUS(bxi_face_add_washer_control(face, 2.0, NAN, 8, 1, 2.5),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_STATUS(bxi_face_add_washer_control(face, 2.0, 6.0, 2, 1, 2.5),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_MESSAGE("elements is 2");
    CHECK_STATUS(bxi_face_add_washer_control(face, 2.0, 6.0, 8, 0, 2.5),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_STATUS(bxi_face_add_washer_control(face, 2.0, 6.0, 8, 1, INFINITY),
                 BXI_STATUS_INVALID_WASHER_CONTROL);
    CHECK_STATUS(bxi_face_set_outer_loop(face, plate_uv, (size_t)1 << 25),
                 BXI_STATUS_TOO_MANY_POINTS);
    CHECK_MESSAGE("16777216");
    CHECK_STATUS(bxi_face_set_outer_loop_strided(face, plate_uv, 40, 8), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("stride");

    /* A washer control covering no hole: the face meshes, the hole is not a washer hole. */
    CHECK_OK(bxi_face_set_outer_loop(face, plate_uv, 40));
    CHECK_OK(bxi_face_add_hole(face, hole_uv, 12, &h));
    CHECK_OK(bxi_face_add_washer_control(face, 10.0, 20.0, 8, 1, 2.5));
    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    CHECK_OK(bxi_mesh_hole_report(mesh, 0, &report));
    CHECK(report.status == BXI_HOLE_STATUS_NOT_WASHER);
    CHECK_OK(bxi_face_validate(face, NULL));

    /* ---- NULL for every pointer argument ------------------------------------------------- */
    CHECK_STATUS(bxi_face_new(5.0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("bxi_face_new");
    CHECK_STATUS(bxi_face_set_name(NULL, "x"), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_name(face, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("bxi_face_set_name");
    CHECK_STATUS(bxi_face_set_outer_loop(NULL, plate_uv, 40), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_outer_loop(face, NULL, 40), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_outer_loop_strided(face, NULL, 40, 16), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole(NULL, hole_uv, 12, &h), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole(face, NULL, 12, &h), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole(face, hole_uv, 12, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole_strided(face, NULL, 12, 16, &h), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_hole_strided(face, hole_uv, 12, 16, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_add_washer_control(NULL, 2.0, 6.0, 8, 1, 2.5), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_crash_direction(NULL, 1.0, 0.0), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_validate(NULL, NULL), BXI_STATUS_NULL_POINTER);
    CHECK(bxi_face_hole_count(NULL) == 0);
    CHECK_STATUS(bxi_face_hole_fit(NULL, 0, &fit), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_hole_fit(face, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_face(NULL, NULL, &freed_mesh), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_face(face, NULL, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("bxi_mesh_face");
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, NULL, 3, ubuf, 1, &freed_mesh),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, dbuf, 2, NULL, 1, &freed_mesh),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, dbuf, 2, ubuf, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK(bxi_mesh_node_count(NULL) == 0);
    CHECK(bxi_mesh_element_count(NULL) == 0);
    CHECK(bxi_mesh_zone_count(NULL) == 0);
    CHECK(bxi_mesh_outer_node_count(NULL) == 0);
    CHECK(bxi_mesh_hole_count(NULL) == 0);
    CHECK_STATUS(bxi_mesh_copy_nodes(NULL, dbuf, 4, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, dbuf, 4, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, NULL, BIG, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, NULL, BIG, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, ubuf, 4, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_element_zones(mesh, NULL, BIG, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_outer_nodes(mesh, NULL, BIG, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_outer_nodes(mesh, ubuf, 4, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_hole_report(NULL, 0, &report), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_hole_report(mesh, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_hole_reason(mesh, 0, cbuf, 2, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_hole_template(mesh, 0, cbuf, 2, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_hole_warning(mesh, 0, 0, cbuf, 2, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_zone_info(NULL, 0, &zone), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_zone_info(mesh, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_zone_loop_point_count(mesh, 0, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, 0, 0, NULL, BIG, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, 0, 0, dbuf, 4, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_options_new(NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_options_set_area_factor(NULL, 1.5), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_options_set_direction_method(NULL, 0), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_options_set_washer_template(NULL, "TM_8_1_1_1"), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_quality(NULL, NULL, &quality), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_quality(mesh, NULL, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_OK(bxi_mesh_quality(mesh, NULL, &quality));
    CHECK_STATUS(bxi_quality_summary(NULL, &figures), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_summary(quality, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_criterion(quality, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_copy_worst(quality, 0, NULL, BIG, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_copy_worst(quality, 0, sbuf, 2, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_format_table(quality, cbuf, 2, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_last_error_message(cbuf, 2, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_last_error_location(NULL), BXI_STATUS_NULL_POINTER);
    /* Frees of NULL are no-ops. */
    bxi_face_free(NULL);
    bxi_mesh_free(NULL);
    bxi_options_free(NULL);
    bxi_quality_free(NULL);

    /* ---- buffers of length 0 and 1: refused, nothing written ----------------------------- */
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, NULL, 0, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, dbuf, 1, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(dbuf[0] == -1.0 && written == 99);
    CHECK_MESSAGE("bxi_mesh_copy_nodes");
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, NULL, 0, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, ubuf, 1, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(ubuf[0] == 7 && written == 99);
    CHECK_STATUS(bxi_mesh_copy_element_zones(mesh, ubuf, 1, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_mesh_copy_outer_nodes(mesh, NULL, 0, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_mesh_copy_outer_nodes(mesh, ubuf, 1, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(ubuf[0] == 7 && written == 99);
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, 0, 0, dbuf, 1, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_quality_format_table(quality, NULL, 0, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(needed > 2);
    CHECK_STATUS(bxi_quality_format_table(quality, cbuf, 1, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(cbuf[0] == '#');
    CHECK_STATUS(bxi_last_error_message(cbuf, 1, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(cbuf[0] == '#' && needed > 1);
    CHECK_STATUS(bxi_last_error_message(NULL, 0, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    /* A hole with no warnings: its first warning is past the end, whatever the buffer. */
    CHECK_STATUS(bxi_mesh_hole_warning(mesh, 0, 0, NULL, 0, &needed), BXI_STATUS_INDEX_OUT_OF_RANGE);

    /* ---- indices out of range ------------------------------------------------------------ */
    CHECK_STATUS(bxi_mesh_hole_report(mesh, 1, &report), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_mesh_hole_report(mesh, (size_t)-1, &report), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_mesh_zone_info(mesh, 1000000, &zone), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_face_hole_fit(face, 5, &fit), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_quality_criterion(quality, 9999, &stats), BXI_STATUS_INVALID_ARGUMENT);
    CHECK(strlen(bxi_status_str(123456)) > 0);
    CHECK(bxi_criterion_name(9999) == NULL);

    /* ---- handles used after free: refused, never dereferenced ---------------------------- */
    CHECK_OK(bxi_face_new(5.0, &freed));
    bxi_face_free(freed);
    CHECK_STATUS(bxi_face_set_outer_loop(freed, plate_uv, 40), BXI_STATUS_INVALID_HANDLE);
    CHECK_MESSAGE("bxi_face_set_outer_loop");
    CHECK_STATUS(bxi_face_validate(freed, NULL), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_face(freed, NULL, &freed_mesh), BXI_STATUS_INVALID_HANDLE);
    CHECK(bxi_face_hole_count(freed) == 0);
    bxi_face_free(freed); /* double free: refused, sets the last error */
    CHECK_MESSAGE("bxi_face_free");
    CHECK_OK(bxi_options_new(&freed_options));
    bxi_options_free(freed_options);
    CHECK_STATUS(bxi_options_set_area_factor(freed_options, 1.5), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_face(face, freed_options, &freed_mesh), BXI_STATUS_INVALID_HANDLE);
    CHECK_OK(bxi_mesh_face(face, NULL, &freed_mesh));
    bxi_mesh_free(freed_mesh);
    CHECK(bxi_mesh_node_count(freed_mesh) == 0);
    CHECK_STATUS(bxi_mesh_copy_nodes(freed_mesh, dbuf, 4, &written), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_quality(freed_mesh, NULL, &freed_quality), BXI_STATUS_INVALID_HANDLE);
    bxi_mesh_free(freed_mesh);
    CHECK_OK(bxi_mesh_quality(mesh, NULL, &freed_quality));
    bxi_quality_free(freed_quality);
    CHECK_STATUS(bxi_quality_summary(freed_quality, &figures), BXI_STATUS_INVALID_HANDLE);
    /* A handle of the wrong type, and a pointer boximprint never made. */
    CHECK_STATUS(bxi_face_validate((const bxi_face *)mesh, NULL), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_copy_nodes((const bxi_mesh *)&dbuf[0], dbuf, 4, &written),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_OK(bxi_last_error_location(&loc));

    /* Bad option values. */
    CHECK_OK(bxi_options_new(&options));
    CHECK_STATUS(bxi_options_set_area_factor(options, NAN), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(bxi_options_set_circle_tolerance(options, -1.0), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(bxi_options_set_direction_method(options, 77), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(bxi_options_set_washer_template(options, "TM_nonsense"),
                 BXI_STATUS_INVALID_TEMPLATE);

    batch_slots();

    bxi_options_free(options);
    bxi_quality_free(quality);
    bxi_mesh_free(mesh);
    bxi_face_free(face);
    return check_report("test_bad_input");
}
