#include "time/Threads.hpp"

#include <stdexcept>
#include <string>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace aeromol::time {

int threadCount() {
#ifdef _OPENMP
  return omp_get_max_threads();
#else
  return 1;
#endif
}

void setThreadCount(int n) {
  if (n < 1) throw std::invalid_argument("thread count must be at least 1, got " + std::to_string(n));
#ifdef _OPENMP
  omp_set_num_threads(n);
#else
  if (n != 1) throw std::invalid_argument("this build has no OpenMP: only 1 thread is available");
#endif
}

bool threadsAvailable() {
#ifdef _OPENMP
  return true;
#else
  return false;
#endif
}

}  // namespace aeromol::time
