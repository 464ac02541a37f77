#define _POSIX_C_SOURCE 200112L /* pthread barriers under strict C99 */
/* Threads: the same faces meshed from 8 threads at once through the C API must give, bit for
 * bit, the nodes and elements a single thread gets; and the last error is per thread: each
 * thread's failing call leaves its own message, whatever the other threads do meanwhile. */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#define THREADS 8
#define FACES 3
#define PI 3.14159265358979323846

typedef struct {
    double *nodes;
    size_t node_doubles;
    uint32_t *elements;
    size_t element_ints;
} result;

static bxi_face *faces[FACES];
static result reference[FACES];
static pthread_barrier_t barrier;
/* Rounds of all faces per thread: 2, or 1 with --quick (under memcheck, 30 times slower). */
static size_t rounds = 2;

/* A w x h plate at Eg 5 with `holes` bolt holes of radius 4 along its middle. */
static bxi_face *make_face(double w, double h, int holes) {
    double outer[2 * 200], hole[2 * 12];
    size_t n = 0, i, k;
    int j;
    bxi_face *f = NULL;
    size_t nw = (size_t)(w / 5.0), nh = (size_t)(h / 5.0);
    for (i = 0; i < nw; i++) { outer[2 * n] = 5.0 * i; outer[2 * n++ + 1] = 0.0; }
    for (i = 0; i < nh; i++) { outer[2 * n] = w; outer[2 * n++ + 1] = 5.0 * i; }
    for (i = 0; i < nw; i++) { outer[2 * n] = w - 5.0 * i; outer[2 * n++ + 1] = h; }
    for (i = 0; i < nh; i++) { outer[2 * n] = 0.0; outer[2 * n++ + 1] = h - 5.0 * i; }
    if (bxi_face_new(5.0, &f) || bxi_face_set_outer_loop(f, outer, n)) {
        return NULL;
    }
    for (j = 0; j < holes; j++) {
        double cx = w * (j + 1) / (holes + 1);
        for (i = 0; i < 12; i++) {
            hole[2 * i] = cx + 4.0 * cos(i * PI / 6.0);
            hole[2 * i + 1] = h / 2 + 4.0 * sin(i * PI / 6.0);
        }
        if (bxi_face_add_hole(f, hole, 12, &k)) {
            return NULL;
        }
    }
    if (bxi_face_add_washer_control(f, 2.0, 6.0, 8, 1, 2.5)) {
        return NULL;
    }
    return f;
}

/* Meshes face `i` and copies its arrays out; 0 on success. */
static int mesh_once(size_t i, result *out) {
    bxi_mesh *m = NULL;
    size_t written;
    int bad = 0;
    if (bxi_mesh_face(faces[i], NULL, &m) != BXI_STATUS_OK) {
        return 1;
    }
    out->node_doubles = 2 * bxi_mesh_node_count(m);
    out->element_ints = 4 * bxi_mesh_element_count(m);
    out->nodes = malloc(out->node_doubles * sizeof(double));
    out->elements = malloc(out->element_ints * sizeof(uint32_t));
    if (!out->nodes || !out->elements ||
        bxi_mesh_copy_nodes(m, out->nodes, out->node_doubles, &written) ||
        written != out->node_doubles ||
        bxi_mesh_copy_elements(m, out->elements, out->element_ints, &written) ||
        written != out->element_ints) {
        bad = 1;
    }
    bxi_mesh_free(m);
    return bad;
}

static void release(result *r) {
    free(r->nodes);
    free(r->elements);
    r->nodes = NULL;
    r->elements = NULL;
}

static int same(const result *a, const result *b) {
    return a->node_doubles == b->node_doubles && a->element_ints == b->element_ints &&
           memcmp(a->nodes, b->nodes, a->node_doubles * sizeof(double)) == 0 &&
           memcmp(a->elements, b->elements, a->element_ints * sizeof(uint32_t)) == 0;
}

typedef struct {
    int id;
    int mismatches;
    int failures;
    int wrong_messages;
} worker;

static void *work(void *arg) {
    worker *w = arg;
    char want[64], got[1024];
    size_t needed, r, i;
    bxi_face *f = NULL;
    /* An error of this thread's own, set before every thread starts meshing. */
    snprintf(want, sizeof want, "got -%d.5", w->id + 1);
    if (bxi_face_new(-(w->id + 1) - 0.5, &f) != BXI_STATUS_INVALID_ELEMENT_SIZE) {
        w->failures++;
    }
    pthread_barrier_wait(&barrier);
    for (r = 0; r < rounds; r++) {
        /* Each thread starts on a different face, so different faces run at once too. */
        for (i = 0; i < FACES; i++) {
            size_t face = (i + (size_t)w->id) % FACES;
            result mine;
            memset(&mine, 0, sizeof mine);
            if (mesh_once(face, &mine)) {
                w->failures++;
            } else if (!same(&mine, &reference[face])) {
                w->mismatches++;
            }
            release(&mine);
        }
    }
    pthread_barrier_wait(&barrier);
    /* Successful calls leave the last error alone, and no other thread's error replaced it. */
    if (bxi_last_error_message(got, sizeof got, &needed) != BXI_STATUS_OK ||
        strstr(got, want) == NULL || strstr(got, "bxi_face_new") == NULL) {
        w->wrong_messages++;
    }
    return NULL;
}

int main(int argc, char **argv) {
    pthread_t threads[THREADS];
    worker workers[THREADS];
    size_t i;
    int t;
    if (argc > 1 && strcmp(argv[1], "--quick") == 0) {
        rounds = 1;
    }
    faces[0] = make_face(100.0, 50.0, 1);
    faces[1] = make_face(150.0, 60.0, 3);
    faces[2] = make_face(80.0, 80.0, 0);
    for (i = 0; i < FACES; i++) {
        CHECK(faces[i] != NULL);
        if (faces[i] == NULL) {
            return check_report("test_threads");
        }
        CHECK(mesh_once(i, &reference[i]) == 0);
        CHECK(reference[i].element_ints > 0);
    }
    CHECK(pthread_barrier_init(&barrier, NULL, THREADS) == 0);
    for (t = 0; t < THREADS; t++) {
        memset(&workers[t], 0, sizeof workers[t]);
        workers[t].id = t;
        CHECK(pthread_create(&threads[t], NULL, work, &workers[t]) == 0);
    }
    for (t = 0; t < THREADS; t++) {
        CHECK(pthread_join(threads[t], NULL) == 0);
        CHECK(workers[t].failures == 0);
        CHECK(workers[t].mismatches == 0);
        CHECK(workers[t].wrong_messages == 0);
        if (workers[t].failures + workers[t].mismatches + workers[t].wrong_messages) {
            fprintf(stderr, "  thread %d: %d failures, %d mismatches, %d wrong messages\n", t,
                    workers[t].failures, workers[t].mismatches, workers[t].wrong_messages);
        }
    }
    pthread_barrier_destroy(&barrier);
    for (i = 0; i < FACES; i++) {
        release(&reference[i]);
        bxi_face_free(faces[i]);
    }
    return check_report("test_threads");
}
