#pragma once
/// What a results folder's meta.yaml says about its completeness (CONTRACT.md section 12):
/// `merge` and `check` refuse partial sets unless --allow-partial.
#include <string>
#include <vector>

namespace uneven::bench {

struct FolderState {
  bool finished = false;                 ///< the run ended and wrote its end time (not killed)
  bool interrupted = false;              ///< stopped by SIGINT before every row was done
  int shard_index = 1, shard_count = 1;  ///< the shard the folder holds (merged: 1/1)
  bool merged = false;
  bool complete = false;  ///< finished, not interrupted, every shard present
  std::string why;        ///< what is missing, when not complete
};

/// Reads DIR/meta.yaml. Throws InputError naming the file when it is missing or unreadable.
FolderState folder_state(const std::string& dir);

}  // namespace uneven::bench
