#pragma once
// Joining the shard outputs of one study (`ccflutter merge`, `ccflutter run --shard I/N`).

#include <string>
#include <vector>

#include "ccflutter/io/result_file.hpp"

namespace ccflutter::io {

/// Join shards of one study into one result. The shards must share study_yaml, swept_keys and
/// the study_cases they record; a case index or id in two shards is an error (InputError naming the
/// files by `names`, "shard 1", ... where not given). Cases come out in index order; complete =
/// every shard complete and every index 0..n-1 present (n = study_cases, else the largest index +
/// 1). Provenance (name, versions, command line) is the first shard's, created_utc the latest.
ResultFile merge_shards(std::vector<ResultFile> shards, const std::vector<std::string>& names = {});

}  // namespace ccflutter::io
