#pragma once
// Which triaxlab made a result: the release version and the git commit of the build.

namespace triaxlab {

/// The project version, e.g. "0.1.0".
const char* version();
/// The git commit the program was built from (12 hex digits, "-modified" when the checkout had
/// uncommitted changes), "unknown" outside a git checkout.
const char* commit();

}  // namespace triaxlab
