/* Every bxi_quality call: a host mesh's report (values checked against hand-computed
 * ones), thresholds from options, worst ids, the table, NULLs, short buffers and bad
 * handles. */
#include "boximprint.h"

#include "check.h"

#include <math.h>
#include <string.h>

/* Element 0: the unit square (quad). Element 1: a right triangle with legs 1.
 * Element 2: a clockwise (inverted) quad. Eg = 1. */
static const double uv[] = {0, 0, 1, 0, 1, 1, 0, 1, 2, 0, 3, 0, 3, 1, 2, 1};
static const uint32_t elements[] = {0, 1, 2, 3, 1, 4, 2, UINT32_MAX, 4, 7, 6, 5};

#define NEAR(a, b) (fabs((a) - (b)) <= 1e-9 * (1.0 + fabs(b)))

int main(void) {
    bxi_mesh *mesh = NULL, *square = NULL;
    bxi_quality *q = NULL, *freed = NULL;
    bxi_options *options = NULL;
    bxi_mesh_figures s;
    bxi_criterion_stats c;
    size_t worst[16], written = 99, needed = 0, one[1] = {7};
    char table[4096], tiny[1] = {'#'};
    uint32_t k;

    /* The square alone: every value known exactly. */
    CHECK_OK(bxi_mesh_new_from_arrays(1.0, uv, 4, elements, 1, &square));
    CHECK_OK(bxi_mesh_quality(square, NULL, &q));
    CHECK_OK(bxi_quality_summary(q, &s));
    CHECK(s.elements == 1 && s.quads == 1 && s.triangles == 0);
    CHECK(s.tria_percent == 0.0 && !s.tria_percent_failed && s.tria_percent_threshold == 5.0);
    CHECK(s.inverted == 0 && s.failed_elements == 0);
    CHECK(s.has_time_step && s.time_step_element == 0);
    /* min_length of a square = area / longest diagonal = 1 / sqrt 2; steel c = 5.422e6 mm/s */
    CHECK(fabs(s.time_step * 5.422e6 - 1.0 / sqrt(2.0)) < 1e-3);
    CHECK(s.has_condition_number && s.condition_quad == 1.0);
    CHECK(s.crash_goal_met);
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_MIN_LENGTH, &c));
    CHECK(c.has_threshold && NEAR(c.threshold, 0.5));
    CHECK(c.has_values && NEAR(c.min, 1.0 / sqrt(2.0)) && NEAR(c.max, c.min));
    CHECK(c.failed == 0 && c.failed_percent == 0.0);
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_MIN_EDGE, &c));
    CHECK(!c.has_threshold && NEAR(c.min, 1.0));
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_QUAD_MIN_ANGLE_DEG, &c));
    CHECK(NEAR(c.min, 90.0) && NEAR(c.threshold, 30.0));
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_TRIA_MIN_ANGLE_DEG, &c));
    CHECK(!c.has_values && c.worst_count == 0); /* no triangles */
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_SCALED_JACOBIAN, &c));
    CHECK(NEAR(c.min, 1.0));
    bxi_quality_free(q);

    /* Options reach the thresholds: a min_length factor of 0.8 makes the square fail. */
    CHECK_OK(bxi_options_new(&options));
    CHECK_OK(bxi_options_set_min_length_factor(options, 0.8));
    CHECK_OK(bxi_mesh_quality(square, options, &q));
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_MIN_LENGTH, &c));
    CHECK(NEAR(c.threshold, 0.8) && c.failed == 1 && c.failed_percent == 100.0);
    CHECK(c.worst_count == 1);
    CHECK_OK(bxi_quality_copy_worst(q, BXI_CRITERION_MIN_LENGTH, worst, 16, &written));
    CHECK(written == 1 && worst[0] == 0);
    CHECK_OK(bxi_quality_summary(q, &s));
    CHECK(s.failed_elements == 1 && !s.crash_goal_met); /* a min_length failure */
    bxi_quality_free(q);
    /* Condition weights: leaving out all but the quad term gives exactly M_qd. */
    CHECK_OK(bxi_options_set_condition_weight_angle(options, 0.0));
    CHECK_OK(bxi_options_set_condition_weight_size(options, 0.0));
    CHECK_OK(bxi_options_set_condition_weight_distortion(options, 0.0));
    CHECK_OK(bxi_options_set_condition_weight_quad(options, 2.0));
    CHECK_STATUS(bxi_options_set_condition_weight_quad(options, -1.0), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(bxi_options_set_condition_weight_angle(options, NAN), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_STATUS(bxi_options_set_condition_weight_size(NULL, 1.0), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_options_set_condition_weight_distortion(options, INFINITY),
                 BXI_STATUS_INVALID_ARGUMENT);
    CHECK_OK(bxi_mesh_quality(square, options, &q));
    CHECK_OK(bxi_quality_summary(q, &s));
    CHECK(s.has_condition_number && NEAR(s.condition_number, 1.0));
    bxi_quality_free(q);
    bxi_options_free(options);

    /* Square, triangle and an inverted quad. */
    CHECK_OK(bxi_mesh_new_from_arrays(1.0, uv, 8, elements, 3, &mesh));
    CHECK_OK(bxi_mesh_quality(mesh, NULL, &q));
    CHECK_OK(bxi_quality_summary(q, &s));
    CHECK(s.elements == 3 && s.quads == 2 && s.triangles == 1);
    CHECK(NEAR(s.tria_percent, 100.0 / 3.0) && s.tria_percent_failed);
    CHECK(s.inverted == 1 && !s.crash_goal_met);
    CHECK(s.failed_elements >= 1);
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_TRIA_MAX_ANGLE_DEG, &c));
    CHECK(NEAR(c.max, 90.0) && c.failed == 0);
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_QUAD_MIN_ANGLE_DEG, &c));
    CHECK(c.failed == 1 && c.worst_count >= 1);
    CHECK_OK(bxi_quality_copy_worst(q, BXI_CRITERION_QUAD_MIN_ANGLE_DEG, worst, 16, &written));
    CHECK(written == c.worst_count && worst[0] == 2); /* the inverted quad ranks worst */

    /* Every criterion answers and has a name; unknown criteria are refused. */
    for (k = 0; k < BXI_CRITERION_COUNT; k++) {
        CHECK_OK(bxi_quality_criterion(q, k, &c));
        CHECK(bxi_criterion_name(k) != NULL);
    }
    CHECK(strcmp(bxi_criterion_name(BXI_CRITERION_MIN_LENGTH), "min_length") == 0);
    CHECK(strcmp(bxi_criterion_name(BXI_CRITERION_TAPER), "taper") == 0);
    CHECK(bxi_criterion_name(BXI_CRITERION_COUNT) == NULL);
    CHECK_STATUS(bxi_quality_criterion(q, BXI_CRITERION_COUNT, &c), BXI_STATUS_INVALID_ARGUMENT);
    CHECK_MESSAGE("bxi_criterion");
    CHECK_STATUS(bxi_quality_copy_worst(q, 99, worst, 16, &written), BXI_STATUS_INVALID_ARGUMENT);

    /* The table. */
    CHECK_OK(bxi_quality_format_table(q, table, sizeof table, &needed));
    CHECK(needed == strlen(table) + 1);
    CHECK(strstr(table, "min_length") != NULL && strstr(table, "tria_max_angle_deg") != NULL);
    CHECK(strstr(table, "inverted") != NULL && strstr(table, "time step") != NULL);
    CHECK_STATUS(bxi_quality_format_table(q, tiny, 0, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_quality_format_table(q, tiny, 1, &needed), BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(tiny[0] == '#' && needed == strlen(table) + 1);
    CHECK_STATUS(bxi_quality_format_table(q, table, sizeof table, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_format_table(q, NULL, sizeof table, &needed),
                 BXI_STATUS_NULL_POINTER);

    /* Short buffers for the worst ids: length 0 and 1 (the list has >= 1 and here 2). */
    CHECK_OK(bxi_quality_criterion(q, BXI_CRITERION_MIN_EDGE, &c));
    CHECK(c.worst_count == 3);
    written = 99;
    CHECK_STATUS(bxi_quality_copy_worst(q, BXI_CRITERION_MIN_EDGE, one, 0, &written),
                 BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK_STATUS(bxi_quality_copy_worst(q, BXI_CRITERION_MIN_EDGE, one, 1, &written),
                 BXI_STATUS_BUFFER_TOO_SMALL);
    CHECK(one[0] == 7 && written == 99);
    CHECK_STATUS(bxi_quality_copy_worst(q, BXI_CRITERION_MIN_EDGE, worst, 16, NULL),
                 BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_copy_worst(q, BXI_CRITERION_MIN_EDGE, NULL, 16, &written),
                 BXI_STATUS_NULL_POINTER);

    /* NULLs and bad handles. */
    CHECK_STATUS(bxi_mesh_quality(mesh, NULL, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_MESSAGE("quality_out");
    CHECK_STATUS(bxi_mesh_quality(NULL, NULL, &freed), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_mesh_quality((const bxi_mesh *)(const void *)q, NULL, &freed),
                 BXI_STATUS_INVALID_HANDLE);
    CHECK_MESSAGE("is a bxi_quality, not a bxi_mesh");
    CHECK_STATUS(bxi_quality_summary(q, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_summary(NULL, &s), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_criterion(q, 0, NULL), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_criterion(NULL, 0, &c), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_copy_worst(NULL, 0, worst, 16, &written), BXI_STATUS_NULL_POINTER);
    CHECK_STATUS(bxi_quality_format_table(NULL, table, sizeof table, &needed),
                 BXI_STATUS_NULL_POINTER);
    CHECK_OK(bxi_mesh_quality(mesh, NULL, &freed));
    bxi_quality_free(freed);
    CHECK_STATUS(bxi_quality_summary(freed, &s), BXI_STATUS_INVALID_HANDLE);
    CHECK_MESSAGE("not a live bxi_quality");
    CHECK_STATUS(bxi_quality_criterion(freed, 0, &c), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_quality_copy_worst(freed, 0, worst, 16, &written), BXI_STATUS_INVALID_HANDLE);
    CHECK_STATUS(bxi_quality_format_table(freed, table, sizeof table, &needed),
                 BXI_STATUS_INVALID_HANDLE);
    bxi_quality_free(freed); /* double free: refused, no crash */
    CHECK_MESSAGE("bxi_quality_free");
    bxi_quality_free((bxi_quality *)(void *)mesh); /* mistyped: refused, the mesh survives */
    CHECK(bxi_mesh_element_count(mesh) == 3);
    bxi_mesh_free(mesh);
    CHECK_STATUS(bxi_mesh_quality(mesh, NULL, &freed), BXI_STATUS_INVALID_HANDLE);
    bxi_quality_free(NULL); /* no-op */

    bxi_quality_free(q);
    bxi_mesh_free(square);
    return check_report("test_quality");
}
