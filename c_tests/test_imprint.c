/* What bxi_mesh_face reports beside the mesh: hole reports (status, fit, control, box,
 * template, reason, warnings) and zone loops, checked against the face; the washer
 * template option; every error path (indices, NULLs, short buffers, freed handles). */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846

static const double plate[] = {0, 0, 100, 0, 100, 50, 0, 50};
static const double slot[] = {60, 20, 80, 20, 80, 30, 60, 30}; /* not a washer hole */

static double signed_area(const double *uv, size_t n) {
    double a = 0;
    size_t i;
    for (i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        a += uv[2 * i] * uv[2 * j + 1] - uv[2 * j] * uv[2 * i + 1];
    }
    return a / 2;
}

static bxi_face *make_face(void) {
    bxi_face *face = NULL;
    double ring[32];
    size_t i, index;
    for (i = 0; i < 16; i++) {
        double t = 2 * PI * (double)i / 16;
        ring[2 * i] = 25 + 4 * cos(t);
        ring[2 * i + 1] = 25 + 4 * sin(t);
    }
    CHECK_OK(bxi_face_new(5.0, &face));
    CHECK_OK(bxi_face_set_outer_loop(face, plate, 4));
    CHECK_OK(bxi_face_add_hole(face, ring, 16, &index));
    CHECK_OK(bxi_face_add_hole(face, slot, 4, &index));
    CHECK_OK(bxi_face_add_washer_control(face, 3.0, 5.0, 8, 1, 3.0));
    return face;
}

static void test_reports(void) {
    bxi_face *face = make_face();
    bxi_mesh *mesh = NULL;
    bxi_hole_report r;
    bxi_zone_info z;
    char text[512], tiny[1] = {'#'};
    size_t needed = 0, written = 0, count = 0, zone, k, elements, total = 0;
    static uint32_t zones[100000];
    static double loop[2 * 10000];
    int saw_box_zone = 0, saw_boolean = 0;

    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    if (mesh == NULL) {
        bxi_face_free(face);
        return;
    }
    elements = bxi_mesh_element_count(mesh);
    CHECK(elements > 0 && elements <= 100000);
    CHECK(bxi_mesh_hole_count(mesh) == 2);

    /* The round hole: fitted, controlled, imprinted with a box around it. */
    CHECK_OK(bxi_mesh_hole_report(mesh, 0, &r));
    CHECK(r.has_fit && r.circular && r.control == 0);
    CHECK(fabs(r.center_u - 25) < 1e-9 && fabs(r.center_v - 25) < 1e-9);
    CHECK(fabs(r.radius - 4) < 1e-9);
    CHECK(r.status == BXI_HOLE_STATUS_IMPRINTED);
    CHECK(r.has_box && r.box_size > 8.0);
    CHECK(fabs(r.box_center_u - 25) < 1e-6 && fabs(r.box_center_v - 25) < 1e-6);
    CHECK(signed_area(r.box_corners, 4) > 0); /* counter-clockwise */
    CHECK(fabs(signed_area(r.box_corners, 4) - r.box_size * r.box_size) < 1e-6);
    CHECK(r.box_segments[0] >= 1 && r.box_angle_deg >= 0 && r.box_angle_deg < 90);
    CHECK_OK(bxi_mesh_hole_template(mesh, 0, text, sizeof text, &needed));
    CHECK(strncmp(text, "TM_", 3) == 0 && needed == strlen(text) + 1);
    CHECK_OK(bxi_mesh_hole_reason(mesh, 0, text, sizeof text, &needed));
    CHECK(text[0] == '\0' && needed == 1);
    for (k = 0; k < r.warning_count; k++) {
        CHECK_OK(bxi_mesh_hole_warning(mesh, 0, k, text, sizeof text, &needed));
        CHECK(needed == strlen(text) + 1 && needed > 1);
    }
    CHECK_STATUS(bxi_mesh_hole_warning(mesh, 0, r.warning_count, text, sizeof text, &needed),
                 BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_MESSAGE("warning");

    /* The slot: not a washer hole, no box, no template, and a reason. */
    CHECK_OK(bxi_mesh_hole_report(mesh, 1, &r));
    CHECK(r.status == BXI_HOLE_STATUS_NOT_WASHER && !r.circular && r.control == -1);
    CHECK(!r.has_box && r.box_size == 0);
    CHECK_OK(bxi_mesh_hole_template(mesh, 1, text, sizeof text, &needed));
    CHECK(text[0] == '\0');
    CHECK_OK(bxi_mesh_hole_reason(mesh, 1, text, sizeof text, &needed));
    CHECK(needed == strlen(text) + 1);

    /* Zones: kinds, holes, element counts that add up, loops oriented as documented. */
    CHECK_OK(bxi_mesh_copy_element_zones(mesh, zones, elements, &written));
    CHECK(written == elements);
    CHECK(bxi_mesh_zone_count(mesh) >= 2);
    for (zone = 0; zone < bxi_mesh_zone_count(mesh); zone++) {
        size_t in_zone = 0, l, e;
        CHECK_OK(bxi_mesh_zone_info(mesh, zone, &z));
        for (e = 0; e < elements; e++) {
            in_zone += zones[e] == zone;
        }
        CHECK(z.element_count == in_zone);
        total += z.element_count;
        CHECK(z.loop_count >= 1);
        if (z.kind == BXI_ZONE_KIND_BOX_WITH_HOLE) {
            saw_box_zone = 1;
            CHECK(z.hole == 0 && z.loop_count == 2);
        } else if (z.kind == BXI_ZONE_KIND_BOOLEAN) {
            saw_boolean = 1;
            CHECK(z.hole == -1 && z.loop_count == 3); /* plate, box, slot */
        }
        for (l = 0; l < z.loop_count; l++) {
            CHECK_OK(bxi_mesh_zone_loop_point_count(mesh, zone, l, &count));
            CHECK(count >= 3 && count <= 10000);
            CHECK_OK(bxi_mesh_copy_zone_loop(mesh, zone, l, loop, 2 * count, &written));
            CHECK(written == 2 * count);
            if (l == 0) {
                CHECK(signed_area(loop, count) > 0);
            } else {
                CHECK(signed_area(loop, count) < 0);
            }
        }
        CHECK_STATUS(bxi_mesh_zone_loop_point_count(mesh, zone, z.loop_count, &count),
                     BXI_STATUS_INDEX_OUT_OF_RANGE);
        CHECK_MESSAGE("loop");
    }
    CHECK(saw_box_zone && saw_boolean && total == elements);

    /* Indices past the end. */
    CHECK_STATUS(bxi_mesh_hole_report(mesh, 2, &r), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_MESSAGE("hole 2 does not exist");
    CHECK_STATUS(bxi_mesh_hole_reason(mesh, 2, text, sizeof text, &needed),
                 BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_mesh_hole_template(mesh, 9, text, sizeof text, &needed),
                 BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_mesh_hole_warning(mesh, 9, 0, text, sizeof text, &needed),
                 BXI_STATUS_INDEX_OUT_OF_RANGE);
    zone = bxi_mesh_zone_count(mesh);
    CHECK_STATUS(bxi_mesh_zone_info(mesh, zone, &z), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_MESSAGE("zone");
    CHECK_STATUS(bxi_mesh_zone_loop_point_count(mesh, zone, 0, &count),
                 BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, zone, 0, loop, 2, &written),
                 BXI_STATUS_INDEX_OUT_OF_RANGE);

    /* Short buffers of length 0 and 1: error, nothing written, size told. */
    CHECK_STATUS(bxi_mesh_hole_template(mesh, 0, tiny, 0, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(needed > 4);
    CHECK_STATUS(bxi_mesh_hole_template(mesh, 0, tiny, 1, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(tiny[0] == '#');
    CHECK_OK(bxi_mesh_hole_reason(mesh, 1, text, sizeof text, &needed));
    if (needed > 1) {
        CHECK_STATUS(bxi_mesh_hole_reason(mesh, 1, tiny, 1, &needed),
                     BXI_STATUS_BUFFER_TOO_SMALL);
        CHECK(tiny[0] == '#');
    }
    CHECK_STATUS(bxi_mesh_hole_reason(mesh, 0, tiny, 0, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(needed == 1);
    CHECK_OK(bxi_mesh_zone_loop_point_count(mesh, 0, 0, &count));
    written = 77;
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, 0, 0, loop, 0, &written),
                 BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, 0, 0, loop, 1, &written),
                 BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(written == 77);

    /* NULL pointers. */
    CHECK_STATUS(bxi_mesh_hole_report(mesh, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("report_out");
    CHECK_STATUS(bxi_mesh_hole_reason(mesh, 0, text, sizeof text, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_hole_template(mesh, 0, NULL, sizeof text, &needed),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_hole_warning(mesh, 0, 0, text, sizeof text, NULL),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_zone_info(mesh, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_zone_loop_point_count(mesh, 0, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, 0, 0, loop, 2 * count, NULL),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, 0, 0, NULL, 2 * count, &written),
                 BXI_STATUS_NULL_POINTER);
    CHECK(bxi_mesh_hole_count(NULL) == 0);
    CHECK_MESSAGE("bxi_mesh_hole_count: mesh is NULL");
    CHECK_STATUS(bxi_mesh_hole_report(NULL, 0, &r), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_zone_info(NULL, 0, &z), BXI_STATUS_NULL_POINTER);

    /* A freed mesh. */
    bxi_mesh_free(mesh);
    CHECK(bxi_mesh_hole_count(mesh) == 0);
    CHECK_MESSAGE("not a live bxi_mesh");
    CHECK_STATUS(bxi_mesh_hole_report(mesh, 0, &r), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_hole_reason(mesh, 0, text, sizeof text, &needed),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_hole_template(mesh, 0, text, sizeof text, &needed),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_hole_warning(mesh, 0, 0, text, sizeof text, &needed),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_zone_info(mesh, 0, &z), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_zone_loop_point_count(mesh, 0, 0, &count), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_copy_zone_loop(mesh, 0, 0, loop, 2, &written),
                 BXI_STATUS_INVALID_HANDLE);
    bxi_face_free(face);
}

static void test_host_mesh_has_no_reports(void) {
    static const double uv[] = {0, 0, 1, 0, 1, 1, 0, 1};
    static const uint32_t quad[] = {0, 1, 2, 3};
    bxi_mesh *mesh = NULL;
    bxi_hole_report r;
    bxi_zone_info z;
    CHECK_OK(bxi_mesh_new_from_arrays(1.0, uv, 4, quad, 1, &mesh));
    CHECK(bxi_mesh_hole_count(mesh) == 0 && bxi_mesh_zone_count(mesh) == 0);
    CHECK_STATUS(bxi_mesh_hole_report(mesh, 0, &r), BXI_STATUS_INDEX_OUT_OF_RANGE);
    CHECK_STATUS(bxi_mesh_zone_info(mesh, 0, &z), BXI_STATUS_INDEX_OUT_OF_RANGE);
    bxi_mesh_free(mesh);
}

static void test_washer_template_option(void) {
    bxi_options *options = NULL;
    bxi_face *face = make_face();
    bxi_mesh *mesh = NULL;
    bxi_hole_report r;
    char name[64];
    size_t needed;
    bxi_status s;

    CHECK_OK(bxi_options_new(&options));
    CHECK_STATUS(bxi_options_set_washer_template(options, "TM_x"), BXI_STATUS_INVALID_TEMPLATE);
    CHECK_MESSAGE("TM_x");
    CHECK_STATUS(bxi_options_set_washer_template(options, "\xff"), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(bxi_options_set_washer_template(NULL, "TM_8_1_1_1"), BXI_STATUS_NULL_POINTER);
    CHECK_OK(bxi_options_set_washer_template(options, "TM_8_1_1_1"));
    s = bxi_mesh_face(face, options, &mesh);
    /* The forced template is used, or meshing says why it cannot be. */
    if (s == BXI_STATUS_OK) {
        CHECK_OK(bxi_mesh_hole_report(mesh, 0, &r));
        if (r.status == BXI_HOLE_STATUS_IMPRINTED) {
            CHECK_OK(bxi_mesh_hole_template(mesh, 0, name, sizeof name, &needed));
            CHECK(strncmp(name, "TM_8_1_1_1", 10) == 0);
        }
        bxi_mesh_free(mesh);
    } else {
        CHECK(mesh == NULL);
        CHECK(s == BXI_STATUS_INVALID_TEMPLATE || s == BXI_STATUS_MESHING_FAILED);
    }
    CHECK_OK(bxi_options_set_washer_template(options, NULL)); /* back to automatic */
    bxi_options_free(options);
    CHECK_STATUS(bxi_options_set_washer_template(options, NULL), BXI_STATUS_INVALID_HANDLE);
    bxi_face_free(face);
}

int main(void) {
    test_reports();
    test_host_mesh_has_no_reports();
    test_washer_template_option();
    return check_report("test_imprint");
}
