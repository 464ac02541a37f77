/* Element sizes measured in 3D from C: a host callback maps a cylinder of radius 40
 * parametrised by (angle in radians, height), so u is stretched 40 times. The mesh must have
 * 3D edges of about Eg (not 40 Eg), a washer hole drawn as a 3D circle (an ellipse in
 * (u, v)) must be imprinted, and every node must be the callback's point of its (u, v). */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define EG 5.0
#define MAX_NODES 20000
#define MAX_ELEMENTS 20000

static int cylinder(void *ctx, double u, double v, double xyz_out[3]) {
    (void)ctx;
    xyz_out[0] = 40.0 * cos(u);
    xyz_out[1] = 40.0 * sin(u);
    xyz_out[2] = v;
    return 0;
}

static double nodes[2 * MAX_NODES], xyz[3 * MAX_NODES];
static uint32_t elements[4 * MAX_ELEMENTS];

/* 1.5 radians (60 of arc) by 80: 12 segments at the bottom, 11 at the top, 16 a side. */
static size_t outer_loop(double *out) {
    size_t n = 0, i;
    for (i = 0; i < 12; i++) { out[2 * n] = 1.5 * i / 12; out[2 * n++ + 1] = 0; }
    for (i = 0; i < 16; i++) { out[2 * n] = 1.5; out[2 * n++ + 1] = 80.0 * i / 16; }
    for (i = 0; i < 11; i++) { out[2 * n] = 1.5 - 1.5 * i / 11; out[2 * n++ + 1] = 80; }
    for (i = 0; i < 16; i++) { out[2 * n] = 0; out[2 * n++ + 1] = 80 - 80.0 * i / 16; }
    return n;
}

static void mesh_cylinder(int with_hole) {
    double outer[2 * 64], hole[2 * 16], sum = 0, lo = 1e300, hi = 0, umax = 0;
    size_t n = outer_loop(outer), index, nodes_n, elements_n, written, e, k, count = 0;
    bxi_face *face = NULL;
    bxi_mesh *mesh = NULL;
    bxi_hole_report report;
    bxi_surface_metric metric;
    char warning[512];
    int exact = 1;
    CHECK_OK(bxi_face_new(EG, &face));
    CHECK_OK(bxi_face_set_outer_loop(face, outer, n));
    if (with_hole) {
        for (k = 0; k < 16; k++) {
            hole[2 * k] = 0.75 + 4.0 * cos(2 * PI * k / 16) / 40.0;
            hole[2 * k + 1] = 40 + 4.0 * sin(2 * PI * k / 16);
        }
        CHECK_OK(bxi_face_add_hole(face, hole, 16, &index));
        CHECK_OK(bxi_face_add_washer_control(face, 3.0, 5.0, 8, 1, 3.0));
    }
    CHECK_OK(bxi_face_set_surface_callback(face, cylinder, NULL));
    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    if (mesh == NULL) {
        bxi_face_free(face);
        return;
    }
    nodes_n = bxi_mesh_node_count(mesh);
    elements_n = bxi_mesh_element_count(mesh);
    CHECK(nodes_n > 0 && nodes_n <= MAX_NODES && elements_n <= MAX_ELEMENTS);
    CHECK_OK(bxi_mesh_copy_nodes(mesh, nodes, 2 * MAX_NODES, &written));
    CHECK_OK(bxi_mesh_copy_xyz(mesh, xyz, 3 * MAX_NODES, &written));
    CHECK_OK(bxi_mesh_copy_elements(mesh, elements, 4 * MAX_ELEMENTS, &written));
    for (k = 0; k < nodes_n; k++) {
        double p[3];
        cylinder(NULL, nodes[2 * k], nodes[2 * k + 1], p);
        exact = exact && p[0] == xyz[3 * k] && p[1] == xyz[3 * k + 1] && p[2] == xyz[3 * k + 2];
        umax = fmax(umax, nodes[2 * k]);
    }
    CHECK(exact);
    CHECK(umax == 1.5); /* the (u, v) mesh stays on the caller's face */
    for (e = 0; e < elements_n; e++) {
        const uint32_t *c = &elements[4 * e];
        size_t corners = c[3] == UINT32_MAX ? 3 : 4;
        for (k = 0; k < corners; k++) {
            const double *a = &xyz[3 * c[k]], *b = &xyz[3 * c[(k + 1) % corners]];
            double l = sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                            (a[2] - b[2]) * (a[2] - b[2])) / EG;
            sum += l;
            lo = fmin(lo, l);
            hi = fmax(hi, l);
            count++;
        }
    }
    printf("cylinder r40 (theta, z), hole %d: %zu elements, 3D edges / Eg mean %.3f min %.3f "
           "max %.3f\n", with_hole, elements_n, sum / (double)count, lo, hi);
    CHECK(fabs(sum / (double)count - 1) < 0.1);
    if (with_hole) {
        CHECK_OK(bxi_mesh_hole_report(mesh, index, &report));
        CHECK(report.status == BXI_HOLE_STATUS_IMPRINTED);
    } else {
        CHECK(lo > 0.5 && hi < 1.5);
    }
    /* The face was meshed in the frame (40 u, v): the map's constant stretch. */
    CHECK_OK(bxi_mesh_surface_metric(mesh, &metric));
    CHECK(metric.corrected && fabs(metric.correction[0] - 40) < 1e-6);
    CHECK(fabs(metric.correction[1]) < 1e-6 && fabs(metric.correction[3] - 1) < 1e-6);
    CHECK(fabs(metric.stretch_max - 40) < 1e-6 && fabs(metric.worst_ratio - 1) < 1e-6);
    CHECK_OK(bxi_mesh_surface_warning(mesh, warning, sizeof warning, &written));
    CHECK(written == 1 && warning[0] == '\0');
    CHECK_STATUS(bxi_mesh_surface_metric(mesh, NULL), BXI_STATUS_NULL_POINTER);
    bxi_mesh_free(mesh);
    bxi_face_free(face);
}

/* A cone (radius 30 + v / 4 over v in [0, 60]): the stretch varies by half, which the mesh
 * reports with a warning naming the worst ratio; a face without a map has no metric. */
static int cone(void *ctx, double u, double v, double xyz_out[3]) {
    double r = 30 + 0.25 * v;
    (void)ctx;
    xyz_out[0] = r * cos(u);
    xyz_out[1] = r * sin(u);
    xyz_out[2] = v;
    return 0;
}

static void varying_stretch(void) {
    static const double outer[] = {0, 0, 1.2, 0, 1.2, 60, 0, 60};
    bxi_face *face = NULL;
    bxi_mesh *mesh = NULL, *flat = NULL;
    bxi_surface_metric metric;
    char warning[512];
    size_t needed = 0;
    CHECK_OK(bxi_face_new(EG, &face));
    CHECK_OK(bxi_face_set_outer_loop(face, outer, 4));
    CHECK_OK(bxi_mesh_face(face, NULL, &flat));
    CHECK_STATUS(bxi_mesh_surface_metric(flat, &metric), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_OK(bxi_mesh_surface_warning(flat, warning, sizeof warning, &needed));
    CHECK(needed == 1);
    CHECK_OK(bxi_face_set_surface_callback(face, cone, NULL));
    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    CHECK_OK(bxi_mesh_surface_metric(mesh, &metric));
    CHECK(metric.corrected && metric.worst_ratio > 1.15 && metric.worst_ratio < 1.3);
    CHECK_OK(bxi_mesh_surface_warning(mesh, warning, sizeof warning, &needed));
    CHECK(strstr(warning, "departs from the corrected mean by a factor up to") != NULL);
    printf("cone: worst ratio %.3f: %s\n", metric.worst_ratio, warning);
    bxi_mesh_free(mesh);
    bxi_mesh_free(flat);
    bxi_face_free(face);
}

int main(void) {
    mesh_cylinder(0);
    mesh_cylinder(1);
    varying_stretch();
    return check_report("test_surface_metric");
}
