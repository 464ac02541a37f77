/* Every bxi_options call: each setter accepts its range and refuses NaN, infinities and
 * out-of-range values; NULL, freed and mistyped handles; the forced direction methods. */
#include "boximprint.h"

#include "check.h"

#include <math.h>

typedef bxi_status (*setter)(bxi_options *, double);

/* Meshes `face` with the direction method forced to `method` and reads which method
 * oriented it. Returns 0 (and fails the test) when the mesh is refused. */
static int forced_direction(const bxi_face *face, bxi_options *options, uint32_t method,
                            bxi_direction_report *d) {
    bxi_mesh *mesh = NULL;
    CHECK_OK(bxi_options_set_direction_method(options, method));
    CHECK_OK(bxi_mesh_face(face, options, &mesh));
    if (mesh == NULL) {
        return 0;
    }
    CHECK_OK(bxi_mesh_direction(mesh, d));
    bxi_mesh_free(mesh);
    return 1;
}

/* The option forces the method, whatever the face would get by default: a 100 x 40
 * rectangle with a crash direction (1, 2) is oriented by the crash direction under AUTO
 * (63.43 degrees), by its MOBB (0 degrees) under MOBB, by the parameter axes under UV, and
 * by a cross field (no face angle, a background mesh) under CROSS_FIELD. */
static void test_forced_direction_methods(void) {
    static const double rect[] = {0, 0, 100, 0, 100, 40, 0, 40};
    bxi_face *face = NULL;
    bxi_options *options = NULL;
    bxi_direction_report d;
    const double user = atan2(2.0, 1.0) * 180.0 / 3.14159265358979323846;

    CHECK_OK(bxi_face_new(5.0, &face));
    CHECK_OK(bxi_face_set_outer_loop(face, rect, 4));
    CHECK_OK(bxi_face_set_crash_direction(face, 1.0, 2.0));
    CHECK_OK(bxi_options_new(&options));
    if (forced_direction(face, options, BXI_DIRECTION_METHOD_AUTO, &d)) {
        CHECK(d.method == BXI_DIRECTION_SOURCE_USER);
        CHECK(d.has_angle && fabs(d.angle_deg - user) < 1e-9);
        CHECK(d.background_elements == 0);
    }
    if (forced_direction(face, options, BXI_DIRECTION_METHOD_MOBB, &d)) {
        CHECK(d.method == BXI_DIRECTION_SOURCE_MOBB);
        CHECK(d.has_angle && fabs(d.angle_deg) < 1e-9);
        CHECK(d.has_area_ratio && fabs(d.area_ratio - 1.0) < 1e-9 && d.mobb_trusted);
    }
    if (forced_direction(face, options, BXI_DIRECTION_METHOD_UV, &d)) {
        CHECK(d.method == BXI_DIRECTION_SOURCE_UV);
        CHECK(d.has_angle && d.angle_deg == 0.0);
        CHECK(d.background_elements == 0);
    }
    if (forced_direction(face, options, BXI_DIRECTION_METHOD_CROSS_FIELD, &d)) {
        CHECK(d.method == BXI_DIRECTION_SOURCE_CROSS_FIELD);
        CHECK(!d.has_angle);
        CHECK(d.background_elements > 0);
        /* The MOBB is still measured and reported. */
        CHECK(d.has_mobb_angle && d.mobb_trusted);
    }
    bxi_options_free(options);
    bxi_face_free(face);
}

struct case_ {
    const char *name;
    setter set;
    double good, too_low, too_high; /* NAN: no bound on that side to test */
};

int main(void) {
    bxi_options *options = NULL, *freed = NULL;
    bxi_face *face = NULL;
    int local = 0;
    size_t i;
    const struct case_ cases[] = {
        {"area_factor", bxi_options_set_area_factor, 3.0, 0.0, NAN},
        {"circle_tolerance", bxi_options_set_circle_tolerance, 0.05, -0.01, 1.5},
        {"min_length_factor", bxi_options_set_min_length_factor, 0.4, 0.0, NAN},
        {"max_edge_factor", bxi_options_set_max_edge_factor, 2.0, -1.0, NAN},
        {"min_scaled_jacobian", bxi_options_set_min_scaled_jacobian, 0.3, -1.5, 1.5},
        {"max_aspect_ratio", bxi_options_set_max_aspect_ratio, 5.0, 0.5, NAN},
        {"max_warpage_deg", bxi_options_set_max_warpage_deg, 10.0, -1.0, 181.0},
        {"max_skew_deg", bxi_options_set_max_skew_deg, 45.0, -1.0, 91.0},
        {"max_taper", bxi_options_set_max_taper, 0.5, -0.1, 1.1},
        {"quad_min_angle_deg", bxi_options_set_quad_min_angle_deg, 40.0, -1.0, 181.0},
        {"quad_max_angle_deg", bxi_options_set_quad_max_angle_deg, 140.0, -1.0, 361.0},
        {"tria_min_angle_deg", bxi_options_set_tria_min_angle_deg, 25.0, -1.0, 181.0},
        {"tria_max_angle_deg", bxi_options_set_tria_max_angle_deg, 130.0, -1.0, 181.0},
        {"max_tria_percent", bxi_options_set_max_tria_percent, 2.0, -1.0, 101.0},
        {"goal_failed_percent", bxi_options_set_goal_failed_percent, 0.01, -0.1, 100.5},
        {"sound_speed", bxi_options_set_sound_speed, 5.0e6, 0.0, NAN},
    };

    CHECK_STATUS(bxi_options_new(NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("options_out");
    CHECK_OK(bxi_options_new(&options));
    CHECK_OK(bxi_options_new(&freed));
    bxi_options_free(freed);

    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const struct case_ *c = &cases[i];
        CHECK_OK(c->set(options, c->good));
        CHECK_STATUS(c->set(options, NAN), BXI_STATUS_INVALID_ARGUMENT);
        CHECK_MESSAGE(c->name);
        CHECK_MESSAGE("NaN");
        CHECK_STATUS(c->set(options, INFINITY), BXI_STATUS_INVALID_ARGUMENT);
        CHECK_STATUS(c->set(options, -INFINITY), BXI_STATUS_INVALID_ARGUMENT);
        if (!isnan(c->too_low)) {
            CHECK_STATUS(c->set(options, c->too_low), BXI_STATUS_INVALID_ARGUMENT);
            CHECK_MESSAGE(c->name);
        }
        if (!isnan(c->too_high)) {
            CHECK_STATUS(c->set(options, c->too_high), BXI_STATUS_INVALID_ARGUMENT);
        }
        CHECK_STATUS(c->set(NULL, c->good), BXI_STATUS_NULL_POINTER);
        CHECK_MESSAGE("options is NULL");
        CHECK_STATUS(c->set(freed, c->good), BXI_STATUS_INVALID_HANDLE);
        CHECK_MESSAGE("not a live bxi_options");
    }

    CHECK_OK(bxi_options_set_direction_method(options, BXI_DIRECTION_METHOD_AUTO));
    CHECK_OK(bxi_options_set_direction_method(options, BXI_DIRECTION_METHOD_MOBB));
    CHECK_OK(bxi_options_set_direction_method(options, BXI_DIRECTION_METHOD_CROSS_FIELD));
    CHECK_OK(bxi_options_set_direction_method(options, BXI_DIRECTION_METHOD_UV));
    CHECK_STATUS(bxi_options_set_direction_method(options, 4), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("bxi_direction_method");
    CHECK_STATUS(bxi_options_set_direction_method(NULL, 0), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_options_set_direction_method(freed, 0), BXI_STATUS_INVALID_HANDLE);

    /* Foreign and mistyped handles. */
    CHECK_STATUS(bxi_options_set_max_taper((bxi_options *)(void *)&local, 0.5),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_OK(bxi_face_new(1.0, &face));
    CHECK_STATUS(bxi_options_set_max_taper((bxi_options *)(void *)face, 0.5),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_MESSAGE("is a bxi_face, not a bxi_options");
    bxi_options_free((bxi_options *)(void *)face); /* refused: the face survives */
    CHECK_OK(bxi_face_set_crash_direction(face, 0.0, 1.0));
    bxi_face_free(face);

    bxi_options_free(NULL); /* no-op */
    bxi_options_free(options);
    bxi_options_free(options); /* double free: refused, no crash */
    CHECK_MESSAGE("bxi_options_free");
    CHECK_MESSAGE("already freed");
    CHECK(local == 0);
    test_forced_direction_methods();
    return check_report("test_options");
}
