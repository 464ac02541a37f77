/* The README's example: a 100 x 50 plate with one bolt hole and its washer control. */
#include <boximprint.h>
#include <math.h>
#include <stdio.h>

int main(void) {
    double outer[2 * 60], hole[2 * 12];
    size_t n = 0, h, i, written;
    bxi_face *face = NULL;
    bxi_mesh *mesh = NULL;
    bxi_quality *quality = NULL;
    bxi_hole_report report;
    bxi_mesh_figures figures;
    char text[256];
    bxi_status s;
    report.status = BXI_HOLE_STATUS_NOT_WASHER;
    for (i = 0; i < 20; i++) { outer[2 * n] = 5.0 * i; outer[2 * n++ + 1] = 0.0; }
    for (i = 0; i < 10; i++) { outer[2 * n] = 100.0; outer[2 * n++ + 1] = 5.0 * i; }
    for (i = 0; i < 20; i++) { outer[2 * n] = 100.0 - 5.0 * i; outer[2 * n++ + 1] = 50.0; }
    for (i = 0; i < 10; i++) { outer[2 * n] = 0.0; outer[2 * n++ + 1] = 50.0 - 5.0 * i; }
    for (i = 0; i < 12; i++) {
        hole[2 * i] = 50.0 + 4.0 * cos(i * 3.14159265358979 / 6.0);
        hole[2 * i + 1] = 25.0 + 4.0 * sin(i * 3.14159265358979 / 6.0);
    }
    if ((s = bxi_face_new(5.0, &face)) || (s = bxi_face_set_outer_loop(face, outer, n)) ||
        (s = bxi_face_add_hole(face, hole, 12, &h)) ||
        (s = bxi_face_add_washer_control(face, 2.0, 6.0, 8, 1, 2.5)) ||
        (s = bxi_mesh_face(face, NULL, &mesh)) || (s = bxi_mesh_hole_report(mesh, h, &report)) ||
        (s = bxi_mesh_hole_template(mesh, h, text, sizeof text, &written)) ||
        (s = bxi_mesh_quality(mesh, NULL, &quality)) ||
        (s = bxi_quality_summary(quality, &figures))) {
        bxi_last_error_message(text, sizeof text, &written);
        fprintf(stderr, "%s: %s\n", bxi_status_str(s), text);
    } else {
        printf("%zu nodes, %zu elements, %.2f %% triangles, %zu failed\n", bxi_mesh_node_count(mesh),
               figures.elements, figures.tria_percent, figures.failed_elements);
        printf("hole %zu: %s, box %.2f at %.1f degrees\n", h,
               report.status == BXI_HOLE_STATUS_IMPRINTED ? text : "no box", report.box_size,
               report.box_angle_deg);
    }
    bxi_quality_free(quality);
    bxi_mesh_free(mesh);
    bxi_face_free(face);
    return s == BXI_STATUS_OK && report.status == BXI_HOLE_STATUS_IMPRINTED ? 0 : 1;
}
