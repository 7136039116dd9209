// A checkpoint as one set (torch-free): the four files of one step, weights.pt and model.json (the model),
// checkpoint.pt (Adam's state) and train_state.json (step, total, options), are written into a fresh folder
// MODEL/checkpoint-<step>/, then MODEL/checkpoint.json, which names that folder and each file's size and
// CRC-32 (zlib's: python3's zlib.crc32 gives the same), is renamed into place: that rename commits the set. A
// kill at any point leaves the previous set or the new one named, never a mix of two steps; resume reads only
// the named set and verifies it. The committed files are also hard-linked into MODEL/ itself, so that
// everything that reads a model folder (Model::load, the Studio, scripts reading train_state.json) sees the
// latest set.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/fs.h"
#include "core/json_io.h"

namespace scr::training {

inline constexpr const char* kCheckpointManifest = "checkpoint.json";
inline constexpr const char* kCheckpointFormat = "scr-checkpoint-1";
// The files of a set, in the order they are written: weights.pt, model.json, checkpoint.pt, train_state.json.
const std::vector<std::string>& checkpoint_files();

struct CheckpointFileRecord {
  std::string name;  // one of checkpoint_files()
  uint64_t bytes = 0;
  std::string crc;  // the content's CRC-32 (zlib's), 8 hex digits; "crc32" in checkpoint.json
};

struct CheckpointManifest {
  int64_t step = 0;         // steps done; train_state.json's step
  int64_t total_steps = 0;  // the run's length when it was written
  std::string set;          // the set's folder, a name inside the model folder ("checkpoint-30")
  std::vector<CheckpointFileRecord> files;
  Json to_json() const;
  // Errors name `where` (a missing key, a set name that leaves the folder, a file that is not one of the set's).
  static CheckpointManifest from_json(const Json& json, const std::string& where);
};

// train_state.json of a checkpoint set: the steps done, the run's length and the options it was made with.
struct TrainState {
  int64_t step = 0;               // "step": a non-negative integer; absent: 0
  Json total_steps;               // "total_steps": the run's length; checked against step where it is an integer
  Json options = Json::object();  // "options": TrainOptions::to_json() of the run that wrote it
  double elapsed_s = 0;           // "elapsed_s": the run's training seconds up to the step (a time budget's
                                  // spent part); absent (before the key): 0
  int64_t head_steps = 0;         // "head_steps": the head phase's steps, once it has finished; absent: 0
  bool complete = false;          // "complete": the run has nothing left to do (both phases); absent: whether
                                  // step reached total_steps
  // Errors name `where` (the file): not an object, a step that is not a non-negative integer or is past
  // total_steps.
  static TrainState from_json(const Json& json, const std::string& where);
  // The options that fix the network and the batch (architecture, width, batch_norm, levels, input size,
  // batch_size) in
  // `options` (this run's TrainOptions::to_json()) are the checkpoint's where it records them; throws naming
  // the first that differs.
  void check_options(const Json& options, const std::string& where) const;
};

// <path> (a set's train_state.json) read and parsed: TrainState::from_json(load_json_file(path)).
TrainState read_train_state(const fs::path& path);

// A file's size and CRC-32 as the manifest records them (the file is read through, in chunks).
CheckpointFileRecord describe_checkpoint_file(const fs::path& path);

// <model_dir>/checkpoint.json; nullopt when there is none. Errors name the file.
std::optional<CheckpointManifest> read_checkpoint_manifest(const fs::path& model_dir);

// Each of the set's files exists with the size and CRC-32 the manifest records, and train_state.json's step is
// the manifest's; throws scr::Error naming the file that differs.
void verify_checkpoint_set(const fs::path& model_dir, const CheckpointManifest& manifest);

// A folder for the set of `step` that does not exist yet: <model_dir>/checkpoint-<step>, or with "-2", "-3", ...
// when a set of that step is there (a checkpoint on stop right after the periodic one).
fs::path new_checkpoint_set_dir(const fs::path& model_dir, int64_t step);

// Commits the set whose four files are complete in `set_dir` (a folder inside model_dir): writes
// checkpoint.json atomically, which from then on names it. Returns the manifest written.
CheckpointManifest commit_checkpoint_set(const fs::path& model_dir, const fs::path& set_dir, int64_t step,
                                         int64_t total_steps);

// Hard-links the named set's files into model_dir (each atomically; copies where links are not possible). After
// a commit, and on resume (a kill between the commit and the links left older files there).
void link_checkpoint_set(const fs::path& model_dir, const CheckpointManifest& manifest);

// What dead runs left in model_dir: temporaries "<file>.tmp-<pid>-<n>" of the folder's own files (the set's
// files, checkpoint.json, metrics.jsonl) and set folders checkpoint.json does not name (none when it cannot be
// read). Call it with the folder's FolderLock held: then no live run is writing them. Returns what it removed
// and the bytes freed.
struct Leftovers {
  std::vector<fs::path> removed;
  uintmax_t bytes = 0;
};
Leftovers remove_checkpoint_leftovers(const fs::path& model_dir);

// The first of model.json, weights.pt, checkpoint.pt, train_state.json and checkpoint.json that model_dir
// holds (a model or a checkpoint a new run would replace); "" when none.
std::string held_model_file(const fs::path& model_dir);

// Removes a model and its checkpoint from model_dir (a new run replacing it): train_state.json first and
// checkpoint.json next, so that a kill part way leaves either the old checkpoint resumable or none.
void remove_model_files(const fs::path& model_dir);

// The metrics log after a resume from `step`: rows logged after it (step > `step`: the killed run's steps
// that the checkpoint does not hold) and unparsable lines (a row cut by a kill) are dropped; the file is
// rewritten atomically when any is. Returns the number of lines dropped; 0 when the file does not exist.
int drop_metrics_after(const fs::path& metrics_file, int64_t step);
// The same on the file's text: the lines kept (each a JSON object with an integer "step" <= `step`, each ending
// in a newline), how many were dropped, and whether the text must be written again (a line dropped, a blank
// line, or no newline at the end).
struct MetricsKept {
  std::string text;
  int dropped = 0;
  bool rewrite = false;
};
MetricsKept keep_metrics_through(const std::string& text, int64_t step);

}  // namespace scr::training
