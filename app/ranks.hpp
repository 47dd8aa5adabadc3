#pragma once
/// The processes of one `mpirun` launch (MPI ranks) that share an ensemble, or this process
/// alone. Built on MPI where the build found it (GRANPILE_MPI, ranks_mpi.cpp), otherwise on one
/// process (ranks_single.cpp); nothing else in granpile knows of MPI.

#include <string>
#include <vector>

namespace granpile {

class Ranks {
 public:
  /// Joins the launch when mpirun started this process (OMPI_COMM_WORLD_SIZE or PMI_SIZE in the
  /// environment) and MPI is built in; otherwise this process is rank 0 of 1.
  Ranks();
  /// Leaves the launch (MPI_Finalize) where it joined one.
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return rank_; }          ///< this process's, from 0
  int size() const { return size_; }          ///< how many share the work
  bool isRoot() const { return rank_ == 0; }  ///< the rank that writes the ensemble's files
  /// Every rank gets the root's `text`.
  std::string broadcast(const std::string& text) const;
  /// The root gets every rank's `text`, by rank; the others get nothing.
  std::vector<std::string> gather(const std::string& text) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool joined_ = false;
};

}  // namespace granpile
