/* An integrator's first program: the version, a face validated, its hole fit, and the
 * quality input path (a host mesh from arrays). Exits non-zero on any surprise. */
#include <boximprint.h>

#include <stdio.h>

int main(void) {
    static const double outer[] = {0, 0, 40, 0, 40, 20, 0, 20};
    static const double hole[] = {23, 10, 21.5, 12.598, 18.5, 12.598,
                                  17, 10, 18.5, 7.402,  21.5, 7.402};
    static const double uv[] = {0, 0, 1, 0, 1, 1, 0, 1};
    static const uint32_t quad[] = {0, 1, 2, 3};
    bxi_face *face = NULL;
    bxi_mesh *mesh = NULL;
    bxi_hole_fit fit;
    size_t index = 0;
    char msg[256];
    size_t needed = 0;

    if (bxi_version_number() != BXI_VERSION_NUMBER) {
        fprintf(stderr, "header version %d.%d.%d does not match library %s\n",
                BXI_VERSION_MAJOR, BXI_VERSION_MINOR, BXI_VERSION_PATCH, bxi_version());
        return 1;
    }
    if (bxi_face_new(2.0, &face) != BXI_STATUS_OK ||
        bxi_face_set_outer_loop(face, outer, 4) != BXI_STATUS_OK ||
        bxi_face_add_hole(face, hole, 6, &index) != BXI_STATUS_OK ||
        bxi_face_validate(face, NULL) != BXI_STATUS_OK ||
        bxi_face_hole_fit(face, 0, &fit) != BXI_STATUS_OK || !fit.circular) {
        bxi_last_error_message(msg, sizeof msg, &needed);
        fprintf(stderr, "face: %s\n", msg);
        return 1;
    }
    {
        /* Until the meshers land the answer is an honest "not implemented", never a mesh. */
        bxi_status s = bxi_mesh_face(face, NULL, &mesh);
        if (s == BXI_STATUS_OK ? mesh == NULL || bxi_mesh_element_count(mesh) == 0
                               : s != BXI_STATUS_NOT_IMPLEMENTED || mesh != NULL) {
            fprintf(stderr, "bxi_mesh_face: status %u, mesh %p\n", (unsigned)s, (void *)mesh);
            return 1;
        }
        bxi_mesh_free(mesh);
        mesh = NULL;
    }
    bxi_face_free(face);
    if (bxi_mesh_new_from_arrays(1.0, uv, 4, quad, 1, &mesh) != BXI_STATUS_OK ||
        bxi_mesh_element_count(mesh) != 1) {
        fprintf(stderr, "mesh from arrays failed\n");
        return 1;
    }
    bxi_mesh_free(mesh);
    printf("boximprint %s: hole radius %.3f at (%.3f, %.3f)\n", bxi_version(), fit.radius,
           fit.center_u, fit.center_v);
    return 0;
}
