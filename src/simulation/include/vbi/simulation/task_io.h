#pragma once
// A task's result as bytes, for the runs that solve tasks in another process: MPI ranks
// send them to rank 0, and `vbi run --shard K/N` writes them into a shard folder that
// `vbi merge` joins. CBOR (RFC 8949) keeps every double bit for bit, so the merged
// summary.json and histories equal a serial run's.
//
// A shard folder holds shard.json (the manifest: vbi version, scene, fingerprint of the
// study's inputs, K/N, the task list) and tasks/task-NNNNNN.cbor, one file per task.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "vbi/simulation/study.h"

namespace vbi::simulation {

std::string encode_result(const RealisationResult& r);
/// Throws vbi::Error when `bytes` is not an encoded result (`what` names it in the message).
RealisationResult decode_result(const std::string& bytes, const std::string& what);

/// A digest of what decides a study's results: the vbi version, the text of the scene
/// files the study and its cases were read from, the case names, realisation counts and
/// seeds, and the run options that change results. Shards with different fingerprints
/// do not belong to one run.
std::string study_fingerprint(const StudySpec& study, const StudyOptions& options);

/// Writes DIR/shard.json and DIR/tasks/ for the tasks `done` (task index, result).
void write_shard(const std::filesystem::path& dir, const StudySpec& study,
                 const StudyOptions& options, std::size_t total_tasks,
                 const std::vector<std::pair<std::size_t, const RealisationResult*>>& done);

/// A shard folder's manifest; throws InputError (exit 2) when DIR is not a shard folder.
nlohmann::json read_shard_manifest(const std::filesystem::path& dir);

/// An executor that takes every task's result from the shard folders instead of solving
/// it. Throws InputError when a shard comes from another scene, version or option set
/// (compared with `study`/`options`), or when a task is missing or given twice.
TaskExecutor shard_reader(const std::vector<std::filesystem::path>& dirs, const StudySpec& study,
                          const StudyOptions& options);

}  // namespace vbi::simulation
