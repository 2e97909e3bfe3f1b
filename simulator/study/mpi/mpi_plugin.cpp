// liqcrit_study_mpi.so: the MPI calls of a study (src/mpi_calls.hpp), the only code of liqcrit
// that links MPI. The study loads it with dlopen when it runs under mpirun or srun.
#include <mpi.h>

#include "../src/mpi_calls.hpp"

namespace {

void init(int* rank, int* ranks) {
  // MPI-2 and later accept no arguments; the launcher passes what it needs in the environment.
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, rank);
  MPI_Comm_size(MPI_COMM_WORLD, ranks);
}

void barrier() {
  MPI_Barrier(MPI_COMM_WORLD);
}

void finalize() {
  MPI_Finalize();
}

int probe(int tag, int* source, int* length) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(MPI_ANY_SOURCE, tag, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return 0;
  MPI_Get_count(&st, MPI_CHAR, length);
  *source = st.MPI_SOURCE;
  return 1;
}

void sendText(const char* data, int length, int destination, int tag) {
  MPI_Send(data, length, MPI_CHAR, destination, tag, MPI_COMM_WORLD);
}

void receiveText(char* data, int length, int source, int tag) {
  MPI_Recv(data, length, MPI_CHAR, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

void sendLong(long value, int destination, int tag) {
  MPI_Send(&value, 1, MPI_LONG, destination, tag, MPI_COMM_WORLD);
}

long receiveLong(int source, int tag) {
  long v = -1;
  MPI_Recv(&v, 1, MPI_LONG, source, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return v;
}

constexpr LiqcritMpiCalls kCalls = {init,     barrier,     finalize, probe,
                                    sendText, receiveText, sendLong, receiveLong};

}  // namespace

extern "C" __attribute__((visibility("default"))) const LiqcritMpiCalls* liqcrit_study_mpi(
    int abi) {
  return abi == liqcrit::study::detail::kLiqcritMpiAbi ? &kCalls : nullptr;
}
