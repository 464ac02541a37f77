/* bxi_mesh_faces: a batch gives bit for bit what one-by-one bxi_mesh_face calls give, on
 * any thread count; a failing face (invalid, freed handle, NULL, failing surface callback)
 * fails only its own slot; progress calls rise by one; a non-zero progress return cancels
 * with every slot NULL and nothing to free (memcheck finds no leak); argument errors
 * write nothing. */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define FACES 7

/* A plate of width w with a bolt hole of radius r, element size eg. */
static bxi_face *make_face(double w, double r, double eg, int clockwise) {
    bxi_face *face = NULL;
    double outer[8] = {0, 0, 0, 0, 0, 40, 0, 40}, ring[32];
    size_t i, index;
    outer[2] = w;
    outer[4] = w;
    if (clockwise) {
        double t0 = outer[2], t1 = outer[3];
        outer[2] = outer[6], outer[3] = outer[7];
        outer[6] = t0, outer[7] = t1;
    }
    for (i = 0; i < 16; i++) {
        double t = 2 * PI * (double)i / 16;
        ring[2 * i] = w / 2 + r * cos(t);
        ring[2 * i + 1] = 20 + r * sin(t);
    }
    CHECK_OK(bxi_face_new(eg, &face));
    CHECK_OK(bxi_face_set_outer_loop(face, outer, 4));
    CHECK_OK(bxi_face_add_hole(face, ring, 16, &index));
    CHECK_OK(bxi_face_add_washer_control(face, 2.0, 6.0, 8, 1, 2.5));
    return face;
}

/* A pure function of (u, v): safe on several threads at once. ctx points to the u beyond
 * which it fails. */
static int bend(void *ctx, double u, double v, double xyz_out[3]) {
    if (u > *(const double *)ctx) {
        return 5;
    }
    xyz_out[0] = 30 * sin(u / 30);
    xyz_out[1] = v;
    xyz_out[2] = 30 * (1 - cos(u / 30));
    return 0;
}

struct progress {
    size_t calls, last_done, total, cancel_at;
    int in_order;
};

static int on_progress(void *ctx, size_t done, size_t total) {
    struct progress *p = (struct progress *)ctx;
    p->calls++;
    p->in_order = p->in_order && done == p->last_done + 1 && total == p->total;
    p->last_done = done;
    return p->cancel_at != 0 && done >= p->cancel_at;
}

/* Whether two meshes are the same bit for bit: nodes, elements, zones and xyz. */
static int same_mesh(const bxi_mesh *a, const bxi_mesh *b) {
    size_t n = bxi_mesh_node_count(a), e = bxi_mesh_element_count(a), wa = 0, wb = 0;
    int same = n == bxi_mesh_node_count(b) && e == bxi_mesh_element_count(b) &&
               bxi_mesh_has_xyz(a) == bxi_mesh_has_xyz(b) && n > 0;
    double *da = malloc(3 * n * sizeof *da), *db = malloc(3 * n * sizeof *db);
    uint32_t *ea = malloc(4 * e * sizeof *ea), *eb = malloc(4 * e * sizeof *eb);
    if (!same || !da || !db || !ea || !eb) {
        same = 0;
    } else {
        same = bxi_mesh_copy_nodes(a, da, 3 * n, &wa) == BXI_STATUS_OK &&
               bxi_mesh_copy_nodes(b, db, 3 * n, &wb) == BXI_STATUS_OK && wa == wb &&
               memcmp(da, db, wa * sizeof *da) == 0;
        same = same && bxi_mesh_copy_xyz(a, da, 3 * n, &wa) == BXI_STATUS_OK &&
               bxi_mesh_copy_xyz(b, db, 3 * n, &wb) == BXI_STATUS_OK && wa == wb &&
               memcmp(da, db, wa * sizeof *da) == 0;
        same = same && bxi_mesh_copy_elements(a, ea, 4 * e, &wa) == BXI_STATUS_OK &&
               bxi_mesh_copy_elements(b, eb, 4 * e, &wb) == BXI_STATUS_OK && wa == wb &&
               memcmp(ea, eb, wa * sizeof *ea) == 0;
        same = same && bxi_mesh_copy_element_zones(a, ea, 4 * e, &wa) == BXI_STATUS_OK &&
               bxi_mesh_copy_element_zones(b, eb, 4 * e, &wb) == BXI_STATUS_OK && wa == wb &&
               memcmp(ea, eb, wa * sizeof *ea) == 0;
    }
    free(da);
    free(db);
    free(ea);
    free(eb);
    return same;
}

static double no_limit = 1e300, limit_20 = 20;

/* Seven faces: 0, 1, 4 plain; 2 clockwise (invalid); 3 bent by a callback; 5 a freed
 * handle; 6 a callback that fails for u > 20. */
static void make_faces(const bxi_face *faces[FACES], bxi_face *owned[FACES]) {
    bxi_face *freed;
    owned[0] = make_face(80, 4, 5, 0);
    owned[1] = make_face(60, 3, 4, 0);
    owned[2] = make_face(60, 3, 4, 1);
    owned[3] = make_face(70, 4, 5, 0);
    CHECK_OK(bxi_face_set_surface_callback(owned[3], bend, &no_limit));
    owned[4] = make_face(90, 5, 6, 0);
    freed = make_face(50, 3, 5, 0);
    bxi_face_free(freed);
    owned[5] = NULL;
    owned[6] = make_face(60, 3, 5, 0);
    CHECK_OK(bxi_face_set_surface_callback(owned[6], bend, &limit_20));
    memcpy(faces, owned, sizeof owned[0] * FACES);
    faces[5] = freed;
}

static void test_batch_is_one_by_one(void) {
    const bxi_face *faces[FACES];
    bxi_face *owned[FACES];
    bxi_mesh *meshes[FACES], *again[FACES], *single;
    bxi_status statuses[FACES], st[FACES];
    bxi_options *options = NULL;
    struct progress p = {0, 0, FACES, 0, 1};
    size_t i;
    int t;
    static const size_t thread_counts[3] = {1, 2, 0};

    make_faces(faces, owned);
    CHECK_OK(bxi_options_new(&options));
    CHECK_STATUS(bxi_mesh_faces(faces, FACES, options, 2, on_progress, &p, meshes, statuses),
                 BXI_STATUS_SOME_FACES_FAILED);
    CHECK_MESSAGE("bxi_mesh_faces: 3 of 7 faces failed; the first, faces[2]: ");
    CHECK_MESSAGE("clockwise");
    CHECK(p.calls == FACES && p.in_order && p.last_done == FACES);
    CHECK(statuses[2] == BXI_STATUS_CLOCKWISE_OUTER_LOOP && meshes[2] == NULL);
    CHECK(statuses[5] == BXI_STATUS_INVALID_HANDLE && meshes[5] == NULL);
    CHECK(statuses[6] == BXI_STATUS_INVALID_SURFACE && meshes[6] == NULL);
    CHECK(bxi_mesh_has_xyz(meshes[3]) && !bxi_mesh_has_xyz(meshes[0]));

    /* Each slot is exactly what bxi_mesh_face gives for that face alone. */
    for (i = 0; i < FACES; i++) {
        single = NULL;
        CHECK_STATUS(bxi_mesh_face(faces[i], options, &single), statuses[i]);
        if (statuses[i] == BXI_STATUS_OK) {
            CHECK(meshes[i] != NULL && single != NULL && same_mesh(meshes[i], single));
        } else {
            CHECK(meshes[i] == NULL && single == NULL);
        }
        bxi_mesh_free(single);
    }

    /* And on any thread count, without progress. */
    for (t = 0; t < 3; t++) {
        CHECK_STATUS(bxi_mesh_faces(faces, FACES, NULL, thread_counts[t], NULL, NULL, again, st),
                     BXI_STATUS_SOME_FACES_FAILED);
        for (i = 0; i < FACES; i++) {
            CHECK(st[i] == statuses[i]);
            CHECK((again[i] == NULL) == (meshes[i] == NULL));
            if (again[i] != NULL && meshes[i] != NULL) {
                CHECK(same_mesh(again[i], meshes[i]));
            }
            bxi_mesh_free(again[i]);
        }
    }

    /* Only good faces: OK. A NULL slot fails alone. */
    {
        const bxi_face *good[3];
        good[0] = faces[0];
        good[1] = faces[3];
        good[2] = faces[4];
        CHECK_OK(bxi_mesh_faces(good, 3, NULL, 0, NULL, NULL, again, st));
        for (i = 0; i < 3; i++) {
            CHECK(st[i] == BXI_STATUS_OK && again[i] != NULL);
            bxi_mesh_free(again[i]);
        }
        good[1] = NULL;
        CHECK_STATUS(bxi_mesh_faces(good, 3, NULL, 1, NULL, NULL, again, st),
                     BXI_STATUS_SOME_FACES_FAILED);
        CHECK_MESSAGE("1 of 3 faces failed; the first, faces[1]: faces[1] is NULL");
        CHECK(st[0] == BXI_STATUS_OK && st[1] == BXI_STATUS_NULL_POINTER && st[2] == BXI_STATUS_OK);
        CHECK(again[0] != NULL && again[1] == NULL && again[2] != NULL);
        for (i = 0; i < 3; i++) {
            bxi_mesh_free(again[i]);
        }
    }

    for (i = 0; i < FACES; i++) {
        bxi_mesh_free(meshes[i]);
        bxi_face_free(owned[i]);
    }
    bxi_options_free(options);
}

static void test_cancel_and_arguments(void) {
    const bxi_face *faces[FACES];
    bxi_face *owned[FACES];
    bxi_mesh *meshes[FACES];
    bxi_status statuses[FACES];
    struct progress p = {0, 0, FACES, 2, 1};
    size_t i;
    int all_null = 1, all_cancelled = 1;

    make_faces(faces, owned);
    CHECK_STATUS(bxi_mesh_faces(faces, FACES, NULL, 1, on_progress, &p, meshes, statuses),
                 BXI_STATUS_CANCELLED);
    CHECK_MESSAGE("cancelled");
    CHECK(p.calls == 2 && p.in_order);
    for (i = 0; i < FACES; i++) {
        all_null = all_null && meshes[i] == NULL;
        all_cancelled = all_cancelled && statuses[i] == BXI_STATUS_CANCELLED;
    }
    CHECK(all_null && all_cancelled);
    /* Cancelling at the last face still cancels: nothing is kept. */
    p.calls = 0, p.last_done = 0, p.cancel_at = FACES;
    CHECK_STATUS(bxi_mesh_faces(faces, FACES, NULL, 2, on_progress, &p, meshes, statuses),
                 BXI_STATUS_CANCELLED);
    CHECK(p.calls == FACES && meshes[0] == NULL && meshes[FACES - 1] == NULL);

    /* Argument errors write nothing. */
    meshes[0] = (bxi_mesh *)&p;
    statuses[0] = (bxi_status)12345;
    CHECK_STATUS(bxi_mesh_faces(NULL, FACES, NULL, 0, NULL, NULL, meshes, statuses),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_faces(faces, FACES, NULL, 0, NULL, NULL, NULL, statuses),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_faces(faces, FACES, NULL, 0, NULL, NULL, meshes, NULL),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_faces(faces, FACES, NULL, 100000, NULL, NULL, meshes, statuses),
                 BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("threads is 100000");
    CHECK_STATUS(bxi_mesh_faces(faces, FACES, (const bxi_options *)(const void *)faces[0], 0,
                                NULL, NULL, meshes, statuses),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK(meshes[0] == (bxi_mesh *)&p && statuses[0] == (bxi_status)12345);
    /* An empty batch is a success with nothing to do. */
    CHECK_OK(bxi_mesh_faces(NULL, 0, NULL, 0, on_progress, &p, NULL, NULL));

    for (i = 0; i < FACES; i++) {
        bxi_face_free(owned[i]);
    }
}

int main(void) {
    test_batch_is_one_by_one();
    test_cancel_and_arguments();
    return check_report("test_batch");
}
