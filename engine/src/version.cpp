#include "triaxlab/version.h"

#include "triaxlab_version_generated.h"

namespace triaxlab {

const char* version() { return TRIAXLAB_VERSION_STRING; }
const char* commit() { return TRIAXLAB_COMMIT_STRING; }

}  // namespace triaxlab
