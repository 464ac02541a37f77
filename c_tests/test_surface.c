/* 3D faces from C: the format's piecewise-linear surface map and a host callback give every
 * node its 3D point (bxi_mesh_has_xyz, bxi_mesh_copy_xyz); a map that fails anywhere (a
 * non-zero return, a non-finite point, a point not written, a node not covered) fails the
 * whole call with BXI_STATUS_INVALID_SURFACE and no mesh; a bad triangulation is refused at
 * once. Also the direction report and the timing of a meshed face. */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <string.h>

#define PI 3.14159265358979323846
#define MAX_NODES 20000

static const double plate[] = {0, 0, 100, 0, 100, 50, 0, 50};

static bxi_face *make_face(void) {
    bxi_face *face = NULL;
    double ring[32];
    size_t i, index;
    for (i = 0; i < 16; i++) {
        double t = 2 * PI * (double)i / 16;
        ring[2 * i] = 30 + 4 * cos(t);
        ring[2 * i + 1] = 25 + 4 * sin(t);
    }
    CHECK_OK(bxi_face_new(5.0, &face));
    CHECK_OK(bxi_face_set_outer_loop(face, plate, 4));
    CHECK_OK(bxi_face_add_hole(face, ring, 16, &index));
    CHECK_OK(bxi_face_add_washer_control(face, 3.0, 5.0, 8, 1, 3.0));
    return face;
}

/* A cylinder of radius 40 around the u axis: v is arc length, so the map is an isometry. */
struct cylinder {
    double radius;
    double fail_above_u; /* return 7 for u beyond this */
    int write_nan;       /* write a NaN instead of z */
    int write_nothing;   /* return 0 without writing */
    unsigned long calls;
};

static int cylinder_map(void *ctx, double u, double v, double xyz_out[3]) {
    struct cylinder *c = (struct cylinder *)ctx;
    c->calls++;
    if (u > c->fail_above_u) {
        return 7;
    }
    if (c->write_nothing) {
        return 0;
    }
    xyz_out[0] = u;
    xyz_out[1] = c->radius * sin(v / c->radius);
    xyz_out[2] = c->write_nan ? NAN : c->radius * (1 - cos(v / c->radius));
    return 0;
}

static double nodes[2 * MAX_NODES], xyz[3 * MAX_NODES];

/* Copies nodes and xyz of a 3D mesh; returns the node count (0 on failure). */
static size_t copy_mesh(const bxi_mesh *mesh) {
    size_t n = bxi_mesh_node_count(mesh), written = 0;
    CHECK(n > 0 && n <= MAX_NODES);
    if (n == 0 || n > MAX_NODES) {
        return 0;
    }
    CHECK(bxi_mesh_has_xyz(mesh));
    CHECK_OK(bxi_mesh_copy_nodes(mesh, nodes, 2 * n, &written));
    CHECK(written == 2 * n);
    written = 0;
    CHECK_OK(bxi_mesh_copy_xyz(mesh, xyz, 3 * n, &written));
    CHECK(written == 3 * n);
    return written == 3 * n ? n : 0;
}

static void test_callback(void) {
    bxi_face *face = make_face();
    bxi_mesh *mesh = NULL, *flat = NULL;
    struct cylinder c = {40.0, 1e300, 0, 0, 0};
    double one[3];
    size_t n, i, written = 7;
    int exact = 1;

    CHECK_OK(bxi_mesh_face(face, NULL, &flat));
    CHECK(!bxi_mesh_has_xyz(flat));
    CHECK_OK(bxi_mesh_copy_xyz(flat, one, 3, &written));
    CHECK(written == 0);

    CHECK_OK(bxi_face_set_surface_callback(face, cylinder_map, &c));
    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    n = mesh ? copy_mesh(mesh) : 0;
    /* Once per node, and four times per sample of its metric (central differences). */
    CHECK(c.calls > n && (c.calls - n) % 4 == 0);
    /* Every node is exactly the callback's point of its (u, v), and the (u, v) mesh is the
     * flat one: the map only adds coordinates. */
    for (i = 0; i < n; i++) {
        double p[3] = {0, 0, 0};
        struct cylinder again = c;
        exact = exact && cylinder_map(&again, nodes[2 * i], nodes[2 * i + 1], p) == 0 &&
                memcmp(p, &xyz[3 * i], sizeof p) == 0;
    }
    CHECK(exact);
    CHECK(n == bxi_mesh_node_count(flat));
    /* A short buffer writes nothing. */
    written = 99;
    one[0] = -1;
    CHECK_STATUS(bxi_mesh_copy_xyz(mesh, one, 3, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(written == 99 && one[0] == -1);
    CHECK_STATUS(bxi_mesh_copy_xyz(mesh, xyz, 3 * MAX_NODES, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_xyz(mesh, NULL, 3 * MAX_NODES, &written), BXI_STATUS_NULL_POINTER);
    bxi_mesh_free(mesh);
    mesh = NULL;

    /* Failures anywhere fail the whole call, never a half mesh. */
    c.fail_above_u = 60;
    CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), BXI_STATUS_INVALID_SURFACE);
    CHECK(mesh == NULL);
    CHECK_MESSAGE("bxi_mesh_face: ");
    CHECK_MESSAGE("surface callback) returned 7 for the point");
    c.fail_above_u = 1e300;
    c.write_nan = 1;
    CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), BXI_STATUS_INVALID_SURFACE);
    CHECK(mesh == NULL);
    CHECK_MESSAGE("non-finite point");
    c.write_nan = 0;
    c.write_nothing = 1;
    CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), BXI_STATUS_INVALID_SURFACE);
    CHECK(mesh == NULL);
    CHECK_MESSAGE("non-finite point");
    c.write_nothing = 0;

    /* NULL removes the map: 2D again. */
    CHECK_OK(bxi_face_set_surface_callback(face, NULL, NULL));
    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    CHECK(mesh != NULL && !bxi_mesh_has_xyz(mesh));
    bxi_mesh_free(mesh);
    CHECK_STATUS(bxi_face_set_surface_callback(NULL, cylinder_map, &c), BXI_STATUS_NULL_POINTER);
    bxi_mesh_free(flat);
    bxi_face_free(face);
    CHECK_STATUS(bxi_face_set_surface_callback(face, cylinder_map, &c), BXI_STATUS_INVALID_HANDLE);
    CHECK(!bxi_mesh_has_xyz((const bxi_mesh *)(const void *)face)); /* a freed face */
}

/* The plate [0, 100] x [0, 50] as a grid of 10 x 5 cells, two triangles each, lifted onto
 * the plane z = 0.1 u + 0.2 v: a piecewise-linear map that reproduces the plane exactly. */
#define GU 11
#define GV 6
static double map_uv[2 * GU * GV], map_xyz[3 * GU * GV];
static uint32_t map_tri[3 * 2 * (GU - 1) * (GV - 1)];

static size_t make_map(void) {
    size_t i, j, t = 0;
    for (j = 0; j < GV; j++) {
        for (i = 0; i < GU; i++) {
            size_t k = j * GU + i;
            map_uv[2 * k] = 10.0 * (double)i;
            map_uv[2 * k + 1] = 10.0 * (double)j;
            map_xyz[3 * k] = map_uv[2 * k];
            map_xyz[3 * k + 1] = map_uv[2 * k + 1];
            map_xyz[3 * k + 2] = 0.1 * map_uv[2 * k] + 0.2 * map_uv[2 * k + 1];
        }
    }
    for (j = 0; j + 1 < GV; j++) {
        for (i = 0; i + 1 < GU; i++) {
            uint32_t a = (uint32_t)(j * GU + i), b = a + 1, c = a + GU + 1, d = a + GU;
            map_tri[t++] = a;
            map_tri[t++] = b;
            map_tri[t++] = c;
            map_tri[t++] = a;
            map_tri[t++] = c;
            map_tri[t++] = d;
        }
    }
    return t / 3;
}

static void test_surface_mesh(void) {
    bxi_face *face = make_face();
    bxi_mesh *mesh = NULL;
    size_t triangles = make_map(), n, i;
    uint32_t bad[3] = {0, 1, 99};
    double worst = 0;
    struct cylinder c = {40.0, 1e300, 0, 0, 0};

    /* Refused at once, naming what is wrong. */
    CHECK_STATUS(bxi_face_set_surface_mesh(face, map_uv, map_xyz, GU * GV, bad, 1),
                 BXI_STATUS_INVALID_SURFACE);
    CHECK_MESSAGE("bxi_face_set_surface_mesh: ");
    CHECK_MESSAGE("triangle 0 refers to point 99");
    CHECK_STATUS(bxi_face_set_surface_mesh(face, map_uv, map_xyz, GU * GV, map_tri, 0),
                 BXI_STATUS_INVALID_SURFACE);
    CHECK_MESSAGE("no triangles");
    CHECK_STATUS(bxi_face_set_surface_mesh(face, NULL, map_xyz, GU * GV, map_tri, triangles),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_surface_mesh(face, map_uv, NULL, GU * GV, map_tri, triangles),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_face_set_surface_mesh(face, map_uv, map_xyz, GU * GV, NULL, triangles),
                 BXI_STATUS_NULL_POINTER);
    map_xyz[5] = INFINITY;
    CHECK_STATUS(bxi_face_set_surface_mesh(face, map_uv, map_xyz, GU * GV, map_tri, triangles),
                 BXI_STATUS_INVALID_SURFACE);
    CHECK_MESSAGE("xyz point 1 is not finite");
    map_xyz[5] = 0.1 * map_uv[2] + 0.2 * map_uv[3];
    CHECK_STATUS(bxi_face_set_surface_mesh(NULL, map_uv, map_xyz, GU * GV, map_tri, triangles),
                 BXI_STATUS_NULL_POINTER);

    /* A map covering half the face: the mesh call names an uncovered node. */
    CHECK_OK(bxi_face_set_surface_mesh(face, map_uv, map_xyz, GU * GV, map_tri, triangles / 2));
    CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), BXI_STATUS_INVALID_SURFACE);
    CHECK(mesh == NULL);
    CHECK_MESSAGE("does not cover node");

    /* The whole map: every node on the plane. */
    CHECK_OK(bxi_face_set_surface_mesh(face, map_uv, map_xyz, GU * GV, map_tri, triangles));
    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    n = mesh ? copy_mesh(mesh) : 0;
    CHECK(n > 0);
    for (i = 0; i < n; i++) {
        double du = fabs(xyz[3 * i] - nodes[2 * i]), dv = fabs(xyz[3 * i + 1] - nodes[2 * i + 1]);
        double dz = fabs(xyz[3 * i + 2] - (0.1 * nodes[2 * i] + 0.2 * nodes[2 * i + 1]));
        worst = fmax(worst, fmax(du, fmax(dv, dz)));
    }
    CHECK(worst < 1e-9);
    bxi_mesh_free(mesh);
    mesh = NULL;

    /* A callback replaces the triangulation, and the triangulation a callback. */
    c.fail_above_u = -1; /* fails everywhere: shows the callback is the map in use */
    CHECK_OK(bxi_face_set_surface_callback(face, cylinder_map, &c));
    CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), BXI_STATUS_INVALID_SURFACE);
    CHECK_OK(bxi_face_set_surface_mesh(face, map_uv, map_xyz, GU * GV, map_tri, triangles));
    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    CHECK(mesh != NULL && bxi_mesh_has_xyz(mesh));
    bxi_mesh_free(mesh);
    bxi_face_free(face);
}

static void test_direction_and_timing(void) {
    bxi_face *face = make_face();
    bxi_mesh *mesh = NULL, *host = NULL;
    bxi_direction_report d;
    bxi_timing t;
    char note[512], tiny[1] = {'#'};
    size_t needed = 0;
    static const double uv[] = {0, 0, 1, 0, 1, 1, 0, 1};
    static const uint32_t quad[] = {0, 1, 2, 3};

    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    if (mesh != NULL) {
        CHECK_OK(bxi_mesh_direction(mesh, &d));
        /* A rectangle: its MOBB is itself (ratio 1), trusted, along the u axis. */
        CHECK(d.method == BXI_DIRECTION_SOURCE_MOBB);
        CHECK(d.has_angle && (fabs(d.angle_deg) < 1e-9 || fabs(d.angle_deg - 90) < 1e-9));
        CHECK(d.has_area_ratio && fabs(d.area_ratio - 1) < 1e-9 && d.mobb_trusted);
        CHECK(d.has_mobb_area && fabs(d.mobb_area - 5000) < 1e-6);
        CHECK(fabs(d.loop_area - 5000) < 1e-6 && d.area_factor == 2.2);
        CHECK(d.background_elements == 0);
        CHECK_OK(bxi_mesh_direction_note(mesh, note, sizeof note, &needed));
        CHECK(needed == strlen(note) + 1);
        CHECK_STATUS(bxi_mesh_direction_note(mesh, tiny, 0, &needed),
                     BXI_STATUS_BUFFER_TOO_SMALL);
        CHECK(tiny[0] == '#');
        CHECK_OK(bxi_mesh_timing(mesh, &t));
        CHECK(t.total_s > 0 && t.validate_s >= 0 && t.direction_s >= 0 && t.imprint_s >= 0);
        CHECK(t.mesh_s > 0 && t.assemble_s >= 0 && t.check_s >= 0 && t.quality_s >= 0);
        CHECK(t.validate_s + t.direction_s + t.imprint_s + t.mesh_s + t.assemble_s + t.check_s +
                  t.quality_s <=
              t.total_s * (1 + 1e-9));
        CHECK_STATUS(bxi_mesh_direction(mesh, NULL), BXI_STATUS_NULL_POINTER);
        CHECK_STATUS(bxi_mesh_timing(mesh, NULL), BXI_STATUS_NULL_POINTER);
        CHECK_STATUS(bxi_mesh_direction_note(mesh, note, sizeof note, NULL),
                     BXI_STATUS_NULL_POINTER);
    }
    /* The crash direction wins and is reported as the user's. */
    CHECK_OK(bxi_face_set_crash_direction(face, 1, 1));
    bxi_mesh_free(mesh);
    mesh = NULL;
    CHECK_OK(bxi_mesh_face(face, NULL, &mesh));
    CHECK_OK(bxi_mesh_direction(mesh, &d));
    CHECK(d.method == BXI_DIRECTION_SOURCE_USER && d.has_angle && fabs(d.angle_deg - 45) < 1e-9);

    /* A host's own mesh has no report. */
    CHECK_OK(bxi_mesh_new_from_arrays(1.0, uv, 4, quad, 1, &host));
    CHECK_STATUS(bxi_mesh_direction(host, &d), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("not made by bxi_mesh_face");
    CHECK_STATUS(bxi_mesh_timing(host, &t), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(bxi_mesh_direction_note(host, note, sizeof note, &needed),
                 BXI_STATUS_INVALID_ARGUMENT);
    CHECK(!bxi_mesh_has_xyz(host));
    bxi_mesh_free(host);
    bxi_mesh_free(mesh);
    CHECK_STATUS(bxi_mesh_timing(mesh, &t), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_direction(NULL, &d), BXI_STATUS_NULL_POINTER);
    bxi_face_free(face);
}

int main(void) {
    test_callback();
    test_surface_mesh();
    test_direction_and_timing();
    return check_report("test_surface");
}
