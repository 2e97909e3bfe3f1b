// The few MPI calls a study makes, reached through a plugin (liqcrit_study_mpi.so, built from
// simulator/study/mpi/) that only a study launched under mpirun or srun loads. The liqcrit
// executable itself does not link MPI: `analyze`, `simulate` and a local study never map libmpi
// and the libraries it pulls in (docs/surfaces.md, "One-shot analyze"). Private to liqcrit_study.
#pragma once

#include <string>

extern "C" {
// Filled by the plugin's liqcrit_study_mpi(kLiqcritMpiAbi); plain C types only.
struct LiqcritMpiCalls {
  // MPI_Init, then this rank and the number of ranks in MPI_COMM_WORLD.
  void (*init)(int* rank, int* ranks);
  void (*barrier)(void);
  void (*finalize)(void);
  // MPI_Iprobe of any source for `tag`: 1 and the sender and the length in chars when a message
  // waits, else 0.
  int (*probe)(int tag, int* source, int* length);
  void (*sendText)(const char* data, int length, int destination, int tag);
  void (*receiveText)(char* data, int length, int source, int tag);
  void (*sendLong)(long value, int destination, int tag);
  long (*receiveLong)(int source, int tag);
};
typedef const struct LiqcritMpiCalls* (*LiqcritMpiEntry)(int abi);
}

namespace liqcrit::study::detail {

// Raised when the plugin and the study disagree on the table above.
inline constexpr int kLiqcritMpiAbi = 1;

// The plugin's calls, loaded on first use from beside the executable (the build tree), from
// ../lib/liqcrit/ beside it or from the install's library folder. Throws std::runtime_error
// naming every place it looked when none loads.
const LiqcritMpiCalls& mpiCalls();

}  // namespace liqcrit::study::detail
