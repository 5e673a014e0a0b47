#pragma once
// Number of threads shared by the residual and the vector operations (OpenMP). The count is a
// property of the run, chosen once by the application: the case key, else OMP_NUM_THREADS, else
// every core. Results do not depend on it (the threaded loops keep the serial order of every sum).
namespace aeromol::time {

// Threads available to this process (1 without OpenMP).
int threadCount();
// Sets the count for the rest of the run (n >= 1); without OpenMP only 1 is accepted.
void setThreadCount(int n);
// Whether the build has OpenMP.
bool threadsAvailable();

}  // namespace aeromol::time
