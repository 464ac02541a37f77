/* The header compiles standalone as strict C99: it includes nothing but the header. */
#include "boximprint.h"

int main(void) {
    return bxi_version_number() == BXI_VERSION_NUMBER ? 0 : 1;
}
