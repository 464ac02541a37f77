/* Every bxi_mesh call: bxi_mesh_face (validation first, then a real mesh or, until the
 * meshers land, NOT_IMPLEMENTED and no mesh), a host mesh from arrays, counts and copies with short
 * buffers of length 0 and 1, NULLs, freed and mistyped handles. */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <string.h>

/* A quad and two triangles, counter-clockwise:
 *      5
 *    /   \
 *  3 ----- 4
 *  |       | \
 *  0 ----- 1 - 2 */
static const double uv[] = {0, 0, 1, 0, 2, 0, 0, 1, 1, 1, 0.5, 2};
static const uint32_t elements[] = {0, 1, 4, 3, 1, 2, 4, UINT32_MAX, 3, 4, 5, UINT32_MAX};

/* What bxi_mesh_face must give for the 100 x 50 plate: either no mesh with
 * BXI_STATUS_NOT_IMPLEMENTED, or a mesh whose outer-loop nodes are the input points unmoved,
 * in input order. Never a mesh together with an error, never an empty "success". */
static void check_meshed_plate(bxi_status s, const bxi_mesh *mesh, const double *plate) {
    if (s == BXI_STATUS_NOT_IMPLEMENTED) {
        CHECK_MESSAGE("not implemented");
        CHECK(mesh == NULL);
        return;
    }
    CHECK_OK(s);
    if (s != BXI_STATUS_OK || mesh == NULL) {
        CHECK(mesh != NULL);
        return;
    }
    {
        size_t n = bxi_mesh_node_count(mesh), written = 0, k;
        uint32_t outer[4];
        static double nodes[2 * 100000];
        CHECK(n >= 4 && 2 * n <= sizeof nodes / sizeof nodes[0]);
        CHECK(bxi_mesh_element_count(mesh) >= 1);
        CHECK(bxi_mesh_outer_node_count(mesh) == 4);
        CHECK_OK(bxi_mesh_copy_outer_nodes(mesh, outer, 4, &written));
        CHECK(written == 4);
        if (2 * n > sizeof nodes / sizeof nodes[0]) {
            return;
        }
        CHECK_OK(bxi_mesh_copy_nodes(mesh, nodes, 2 * n, &written));
        for (k = 0; k < 4 && written == 2 * n; k++) {
            CHECK(outer[k] < n);
            if (outer[k] < n) {
                CHECK(nodes[2 * outer[k]] == plate[2 * k]);
                CHECK(nodes[2 * outer[k] + 1] == plate[2 * k + 1]);
            }
        }
    }
}

static void test_mesh_face(void) {
    static const double plate[] = {0, 0, 100, 0, 100, 50, 0, 50};
    static const double cw[] = {0, 0, 0, 50, 100, 50, 100, 0};
    bxi_face *face = NULL;
    bxi_options *options = NULL;
    bxi_mesh *mesh = NULL;
    bxi_status status;

    CHECK_OK(bxi_face_new(5.0, &face));
    /* Invalid faces are reported as such, before anything else. */
    CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), BXI_STATUS_MISSING_OUTER_LOOP);
    CHECK_MESSAGE("bxi_mesh_face");
    CHECK_OK(bxi_face_set_outer_loop(face, cw, 4));
    CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), BXI_STATUS_CLOCKWISE_OUTER_LOOP);
    CHECK(mesh == NULL);
    /* A valid face: a real mesh, or (until the meshers land) NOT_IMPLEMENTED and no mesh. */
    CHECK_OK(bxi_face_set_outer_loop(face, plate, 4));
    status = bxi_mesh_face(face, NULL, &mesh);
    check_meshed_plate(status, mesh, plate);
    bxi_mesh_free(mesh);
    mesh = NULL;
    CHECK_OK(bxi_options_new(&options));
    status = bxi_mesh_face(face, options, &mesh);
    check_meshed_plate(status, mesh, plate);
    bxi_mesh_free(mesh);
    mesh = NULL;
    /* NULLs and bad handles. */
    CHECK_STATUS(bxi_mesh_face(face, NULL, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("mesh_out");
    CHECK_STATUS(bxi_mesh_face(NULL, NULL, &mesh), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_face((const bxi_face *)(const void *)options, NULL, &mesh),
                 BXI_STATUS_INVALID_HANDLE);
    bxi_options_free(options);
    CHECK_STATUS(bxi_mesh_face(face, options, &mesh), BXI_STATUS_INVALID_HANDLE);
    bxi_face_free(face);
    CHECK_STATUS(bxi_mesh_face(face, NULL, &mesh), BXI_STATUS_INVALID_HANDLE);
    CHECK(mesh == NULL);
}

static void test_from_arrays_and_copies(void) {
    bxi_mesh *mesh = NULL;
    double nodes[12], one_d[1] = {-7.0};
    uint32_t el[12], one_u[1] = {7};
    size_t written = 99, i;

    CHECK_OK(bxi_mesh_new_from_arrays(1.0, uv, 6, elements, 3, &mesh));
    CHECK(mesh != NULL);
    CHECK(bxi_mesh_node_count(mesh) == 6);
    CHECK(bxi_mesh_element_count(mesh) == 3);
    CHECK(bxi_mesh_zone_count(mesh) == 0);
    CHECK(bxi_mesh_outer_node_count(mesh) == 0);

    CHECK_OK(bxi_mesh_copy_nodes(mesh, nodes, 12, &written));
    CHECK(written == 12);
    CHECK(memcmp(nodes, uv, sizeof uv) == 0);
    CHECK_OK(bxi_mesh_copy_elements(mesh, el, 12, &written));
    CHECK(written == 12);
    CHECK(memcmp(el, elements, sizeof elements) == 0);
    CHECK(el[7] == UINT32_MAX);
    /* A larger buffer is fine; the rest is untouched. */
    {
        double big[14];
        big[12] = big[13] = 42.0;
        CHECK_OK(bxi_mesh_copy_nodes(mesh, big, 14, &written));
        CHECK(written == 12 && big[12] == 42.0 && big[13] == 42.0);
    }
    /* No zones and no outer nodes on a host mesh: zero values, any buffer. */
    CHECK_OK(bxi_mesh_copy_element_zones(mesh, NULL, 0, &written));
    CHECK(written == 0);
    CHECK_OK(bxi_mesh_copy_outer_nodes(mesh, one_u, 1, &written));
    CHECK(written == 0 && one_u[0] == 7);

    /* Short buffers of length 0, 1 and needed - 1: error, nothing written. */
    written = 99;
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, one_d, 0, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_MESSAGE("need 12");
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, one_d, 1, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(one_d[0] == -7.0 && written == 99);
    for (i = 0; i < 12; i++) {
        nodes[i] = -1.0;
    }
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, nodes, 11, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(nodes[0] == -1.0 && nodes[10] == -1.0 && written == 99);
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, one_u, 0, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, one_u, 1, &written), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(one_u[0] == 7 && written == 99);
    CHECK_MESSAGE("elements need 12");

    /* NULLs. */
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, nodes, 12, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("written_out");
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, NULL, 12, &written), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("buf is NULL");
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, el, 12, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, NULL, 12, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_element_zones(mesh, el, 12, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_outer_nodes(mesh, el, 12, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_nodes(NULL, nodes, 12, &written), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("mesh is NULL");
    CHECK_STATUS(bxi_mesh_copy_elements(NULL, el, 12, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_element_zones(NULL, el, 12, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_copy_outer_nodes(NULL, el, 12, &written), BXI_STATUS_NULL_POINTER);
    CHECK(bxi_mesh_node_count(NULL) == 0);
    CHECK_MESSAGE("bxi_mesh_node_count: mesh is NULL");
    CHECK(bxi_mesh_element_count(NULL) == 0);
    CHECK(bxi_mesh_zone_count(NULL) == 0);
    CHECK(bxi_mesh_outer_node_count(NULL) == 0);
    bxi_mesh_free(NULL); /* no-op */

    /* Freed: every call refuses it. */
    bxi_mesh_free(mesh);
    CHECK(bxi_mesh_node_count(mesh) == 0);
    CHECK_MESSAGE("not a live bxi_mesh");
    CHECK(bxi_mesh_element_count(mesh) == 0);
    CHECK(bxi_mesh_zone_count(mesh) == 0);
    CHECK(bxi_mesh_outer_node_count(mesh) == 0);
    CHECK_MESSAGE("bxi_mesh_outer_node_count");
    CHECK_STATUS(bxi_mesh_copy_nodes(mesh, nodes, 12, &written), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_copy_elements(mesh, el, 12, &written), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_copy_element_zones(mesh, el, 12, &written), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_mesh_copy_outer_nodes(mesh, el, 12, &written), BXI_STATUS_INVALID_HANDLE);
    bxi_mesh_free(mesh); /* double free: refused, no crash */
    CHECK_MESSAGE("already freed");
}

static void test_bad_arrays(void) {
    bxi_mesh *mesh = NULL;
    double bad_uv[12];
    uint32_t bad_el[12];
    bxi_face *face = NULL;

    memcpy(bad_uv, uv, sizeof uv);
    bad_uv[9] = NAN; /* node 4 */
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, bad_uv, 6, elements, 3, &mesh),
                 BXI_STATUS_NON_FINITE_NODE);
    CHECK_MESSAGE("node 4");

    memcpy(bad_el, elements, sizeof elements);
    bad_el[9] = 6; /* element 2 names a node that does not exist */
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, uv, 6, bad_el, 3, &mesh),
                 BXI_STATUS_INVALID_ELEMENT);
    CHECK_MESSAGE("element 2");
    CHECK_MESSAGE("node 6 does not exist");
    memcpy(bad_el, elements, sizeof elements);
    bad_el[2] = 0; /* element 0 repeats node 0 */
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, uv, 6, bad_el, 3, &mesh),
                 BXI_STATUS_INVALID_ELEMENT);
    CHECK_MESSAGE("element 0");
    CHECK_MESSAGE("appears twice");

    CHECK_STATUS(bxi_mesh_new_from_arrays(0.0, uv, 6, elements, 3, &mesh),
                 BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK_STATUS(bxi_mesh_new_from_arrays(NAN, uv, 6, elements, 3, &mesh),
                 BXI_STATUS_INVALID_ELEMENT_SIZE);
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, NULL, 6, elements, 3, &mesh),
                 BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("uv is NULL");
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, uv, 6, NULL, 3, &mesh), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("elements is NULL");
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, uv, 6, elements, 3, NULL),
                 BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("mesh_out");
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, uv, SIZE_MAX, elements, 3, &mesh),
                 BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("node_count");
    CHECK_STATUS(bxi_mesh_new_from_arrays(1.0, uv, 6, elements, SIZE_MAX / 2, &mesh),
                 BXI_STATUS_INVALID_ARGUMENT);
    CHECK(mesh == NULL);

    /* An empty mesh is a mesh. */
    CHECK_OK(bxi_mesh_new_from_arrays(1.0, NULL, 0, NULL, 0, &mesh));
    CHECK(bxi_mesh_node_count(mesh) == 0 && bxi_mesh_element_count(mesh) == 0);
    bxi_mesh_free(mesh);

    /* A face handle is not a mesh. */
    CHECK_OK(bxi_face_new(1.0, &face));
    CHECK(bxi_mesh_node_count((const bxi_mesh *)(const void *)face) == 0);
    CHECK_MESSAGE("is a bxi_face, not a bxi_mesh");
    bxi_mesh_free((bxi_mesh *)(void *)face);
    CHECK_OK(bxi_face_set_crash_direction(face, 1.0, 1.0));
    bxi_face_free(face);
}

int main(void) {
    test_mesh_face();
    test_from_arrays_and_copies();
    test_bad_arrays();
    return check_report("test_mesh");
}
