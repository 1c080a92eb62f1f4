#include "divecore/version.hpp"

#include <Eigen/Core>

#define DIVECORE_STR2(x) #x
#define DIVECORE_STR(x) DIVECORE_STR2(x)

namespace divecore {

const char* version() { return DIVECORE_VERSION; }

const char* eigen_version() {
  return DIVECORE_STR(EIGEN_WORLD_VERSION) "." DIVECORE_STR(EIGEN_MAJOR_VERSION) "." DIVECORE_STR(EIGEN_MINOR_VERSION);
}

}  // namespace divecore
