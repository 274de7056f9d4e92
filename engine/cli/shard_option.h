#pragma once
// Which shard of a job this process renders: --shard i/N, else the job-array variables of the
// scheduler that started it. The only place those words and variables are read.
#include <string>

#include "batch/batch_runner.h"

namespace vkm::cli {

// --shard i/N (`flag`, "" when not given), else SLURM_ARRAY_TASK_ID (minus SLURM_ARRAY_TASK_MIN)
// of SLURM_ARRAY_TASK_COUNT, else JOB_COMPLETION_INDEX of VKMARCH_SHARD_COUNT (Kubernetes Indexed
// Jobs), else 0/1. A malformed or out-of-range value is Error(Input) naming its source.
Shard shardFromCommandLine(const std::string& flag);

}  // namespace vkm::cli
