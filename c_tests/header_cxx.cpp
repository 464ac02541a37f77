// The header compiles as C++ and its functions link with C linkage. It includes nothing
// but the header.
#include "boximprint.h"

int main() {
    bxi_status s = BXI_STATUS_OK;
    bxi_face *face = nullptr;
    if (bxi_version_number() != BXI_VERSION_NUMBER) {
        return 1;
    }
    s = bxi_face_new(1.0, &face);
    bxi_face_free(face);
    return s == BXI_STATUS_OK ? 0 : 1;
}
