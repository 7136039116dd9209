#include "train/checkpoint_set.h"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"

namespace scr::training {
namespace {

constexpr const char* kMetricsFile = "metrics.jsonl";

bool all_digits(const std::string& t) { return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos; }

// "checkpoint-<step>" or "checkpoint-<step>-<k>": the names new_checkpoint_set_dir gives.
bool is_set_name(const std::string& name) {
  const std::string prefix = "checkpoint-";
  if (name.rfind(prefix, 0) != 0) return false;
  const std::string rest = name.substr(prefix.size());
  const size_t dash = rest.find('-');
  if (dash == std::string::npos) return all_digits(rest);
  return all_digits(rest.substr(0, dash)) && all_digits(rest.substr(dash + 1));
}

// A non-negative integer at `key` of `json`; errors name `where` and the key.
int64_t integer_at(const Json& json, const char* key, const std::string& where) {
  auto it = json.find(key);
  if (it == json.end()) fail(where, std::string("no '") + key + "'");
  if (!it->is_number_integer() || it->get<int64_t>() < 0)
    fail(where, std::string("'") + key + "' is " + it->dump() + ", not a non-negative integer");
  return it->get<int64_t>();
}

uintmax_t bytes_under(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(p, ec)))
    return fs::is_regular_file(fs::symlink_status(p, ec)) ? fs::file_size(p, ec) : 0;
  uintmax_t total = 0;
  for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file(ec)) total += it->file_size(ec);
  return total;
}

void remove_or_fail(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) fail(p.string(), "cannot remove (" + ec.message() + ")");
}

}  // namespace

const std::vector<std::string>& checkpoint_files() {
  static const std::vector<std::string> files = {"weights.pt", "model.json", "checkpoint.pt", "train_state.json"};
  return files;
}

Json CheckpointManifest::to_json() const {
  Json list = Json::array();
  for (const CheckpointFileRecord& f : files) list.push_back({{"name", f.name}, {"bytes", f.bytes}, {"crc32", f.crc}});
  return {{"format", kCheckpointFormat}, {"step", step}, {"total_steps", total_steps}, {"set", set}, {"files", list}};
}

CheckpointManifest CheckpointManifest::from_json(const Json& json, const std::string& where) {
  if (!json.is_object()) fail(where, "not a JSON object");
  const auto found = json.find("format");
  const std::string format = found == json.end()  ? std::string()
                             : found->is_string() ? found->get<std::string>()
                                                  : found->dump();
  if (format != kCheckpointFormat)
    fail(where, "format '" + format + "' is not " + kCheckpointFormat + " (written by another version of scr?)");
  CheckpointManifest m;
  m.step = integer_at(json, "step", where);
  m.total_steps = integer_at(json, "total_steps", where);
  if (m.step > m.total_steps)
    fail(where, "step " + std::to_string(m.step) + " is past the run's " + std::to_string(m.total_steps) + " steps");
  const auto set = json.find("set");
  if (set == json.end() || !set->is_string() || !is_set_name(set->get<std::string>()))
    fail(where, "'set' must name a checkpoint-<step> folder inside the model folder");
  m.set = set->get<std::string>();
  const auto files = json.find("files");
  if (files == json.end() || !files->is_array()) fail(where, "no 'files' list");
  std::set<std::string> seen;
  for (const Json& f : *files) {
    if (!f.is_object() || !f.contains("name") || !f["name"].is_string() || !f.contains("crc32") ||
        !f["crc32"].is_string())
      fail(where, "a 'files' entry is not {\"name\", \"bytes\", \"crc32\"}");
    CheckpointFileRecord r;
    r.name = f["name"].get<std::string>();
    const auto& names = checkpoint_files();
    if (std::find(names.begin(), names.end(), r.name) == names.end() || !seen.insert(r.name).second)
      fail(where, "'files' names '" + r.name + "', not one of a set's four files (or twice)");
    r.bytes = static_cast<uint64_t>(integer_at(f, "bytes", where));
    r.crc = f["crc32"].get<std::string>();
    m.files.push_back(r);
  }
  for (const std::string& name : checkpoint_files())
    if (!seen.count(name)) fail(where, "'files' does not list " + name);
  return m;
}

TrainState TrainState::from_json(const Json& state, const std::string& where) {
  if (!state.is_object()) fail(where, "not a JSON object (a damaged train state)");
  TrainState t;
  t.options = state.value("options", Json::object());
  const Json saved_step = state.value("step", Json(0));
  if (!saved_step.is_number_integer() || saved_step.get<int64_t>() < 0)
    fail(where, "step " + saved_step.dump() + " is not a non-negative integer (a damaged train state)");
  t.step = saved_step.get<int64_t>();
  t.total_steps = state.value("total_steps", Json());
  if (t.total_steps.is_number_integer() && t.step > t.total_steps.get<int64_t>())
    fail(where, "step " + std::to_string(t.step) + " is past its run's " + t.total_steps.dump() +
                    " steps (a damaged train state)");
  const Json elapsed = state.value("elapsed_s", Json(0.0));
  if (!elapsed.is_number() || !std::isfinite(elapsed.get<double>()) || elapsed.get<double>() < 0)
    fail(where, "elapsed_s " + elapsed.dump() + " is not a non-negative number of seconds (a damaged train state)");
  t.elapsed_s = elapsed.get<double>();
  const Json head = state.value("head_steps", Json(0));
  if (!head.is_number_integer() || head.get<int64_t>() < 0)
    fail(where, "head_steps " + head.dump() + " is not a non-negative integer (a damaged train state)");
  t.head_steps = head.get<int64_t>();
  // Before the key: complete when the steps reached the run's length (there was no head phase then).
  const bool reached = t.total_steps.is_number_integer() && t.step >= t.total_steps.get<int64_t>();
  const Json complete = state.value("complete", Json(reached));
  if (!complete.is_boolean())
    fail(where, "complete " + complete.dump() + " is not true or false (a damaged train state)");
  t.complete = complete.get<bool>();
  return t;
}

void TrainState::check_options(const Json& current, const std::string& where) const {
  for (const char* k : {"architecture", "width", "batch_norm", "levels", "input_width", "input_height", "batch_size"}) {
    const Json now = current.is_object() && current.contains(k) ? current[k] : Json();
    if (options.contains(k) && options[k] != now)
      fail(where, std::string("checkpoint was made with ") + k + " = " + options[k].dump() + ", the options say " +
                      now.dump() + " (mismatched checkpoint)");
  }
}

TrainState read_train_state(const fs::path& path) { return TrainState::from_json(load_json_file(path), path.string()); }

CheckpointFileRecord describe_checkpoint_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), std::string("cannot open for reading (") + std::strerror(errno) + ")");
  CheckpointFileRecord r;
  r.name = path.filename().string();
  uLong crc = crc32(0L, Z_NULL, 0);
  std::vector<char> chunk(1 << 20);
  while (in.read(chunk.data(), static_cast<std::streamsize>(chunk.size())) || in.gcount() > 0) {
    crc = crc32(crc, reinterpret_cast<const Bytef*>(chunk.data()), static_cast<uInt>(in.gcount()));
    r.bytes += static_cast<uint64_t>(in.gcount());
  }
  if (in.bad()) fail(path.string(), "read failed");
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08lx", static_cast<unsigned long>(crc));
  r.crc = hex;
  return r;
}

std::optional<CheckpointManifest> read_checkpoint_manifest(const fs::path& model_dir) {
  const fs::path file = model_dir / kCheckpointManifest;
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(file, ec))) return std::nullopt;
  return CheckpointManifest::from_json(load_json_file(file), file.string());
}

void verify_checkpoint_set(const fs::path& model_dir, const CheckpointManifest& m) {
  const fs::path set = model_dir / m.set;
  for (const CheckpointFileRecord& r : m.files) {
    const fs::path file = set / r.name;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      fail(file.string(), std::string("missing: ") + kCheckpointManifest + " names it in the checkpoint of step " +
                              std::to_string(m.step) + " (a removed or moved set?)");
    const CheckpointFileRecord found = describe_checkpoint_file(file);
    if (found.bytes != r.bytes)
      fail(file.string(), std::to_string(found.bytes) + " bytes, " + kCheckpointManifest + " records " +
                              std::to_string(r.bytes) + ": not the file of the checkpoint of step " +
                              std::to_string(m.step) + " (damaged or replaced)");
    if (found.crc != r.crc)
      fail(file.string(), "content CRC-32 " + found.crc + ", " + kCheckpointManifest + " records " + r.crc +
                              ": not the file of the checkpoint of step " + std::to_string(m.step) +
                              " (damaged or replaced)");
  }
  const fs::path state_file = set / "train_state.json";
  const Json state = load_json_file(state_file);
  if (!state.is_object() || !state.contains("step") || state["step"] != Json(m.step))
    fail(state_file.string(), "step " + (state.is_object() && state.contains("step") ? state["step"].dump() : "none") +
                                  ", " + kCheckpointManifest + " says " + std::to_string(m.step) +
                                  ": the files are not one checkpoint");
}

fs::path new_checkpoint_set_dir(const fs::path& model_dir, int64_t step) {
  const std::string base = "checkpoint-" + std::to_string(step);
  fs::path dir = model_dir / base;
  std::error_code ec;
  for (int k = 2; fs::exists(fs::symlink_status(dir, ec)); ++k) dir = model_dir / (base + "-" + std::to_string(k));
  return dir;
}

CheckpointManifest commit_checkpoint_set(const fs::path& model_dir, const fs::path& set_dir, int64_t step,
                                         int64_t total_steps) {
  CheckpointManifest m;
  m.step = step;
  m.total_steps = total_steps;
  m.set = set_dir.filename().string();
  for (const std::string& name : checkpoint_files()) m.files.push_back(describe_checkpoint_file(set_dir / name));
  sync_folder(set_dir);  // the set's entries are on disk before the manifest that names them
  save_json_file(model_dir / kCheckpointManifest, m.to_json());
  sync_folder(model_dir);
  return m;
}

void link_checkpoint_set(const fs::path& model_dir, const CheckpointManifest& m) {
  for (const std::string& name : checkpoint_files()) {  // train_state.json last: scripts read it as "done"
    const fs::path from = model_dir / m.set / name, to = model_dir / name;
    std::error_code ec;
    if (fs::equivalent(from, to, ec)) continue;  // already this set's file
    link_file_atomic(from, to);
  }
}

Leftovers remove_checkpoint_leftovers(const fs::path& model_dir) {
  Leftovers out;
  std::string keep;
  bool manifest_read = true;
  try {
    if (auto m = read_checkpoint_manifest(model_dir)) keep = m->set;
  } catch (const Error&) {
    manifest_read = false;  // a damaged manifest: its set folder cannot be told from the others, keep them all
  }
  std::set<std::string> own(checkpoint_files().begin(), checkpoint_files().end());
  own.insert(kCheckpointManifest);
  own.insert(kMetricsFile);
  std::error_code ec;
  std::vector<fs::path> doomed;
  for (auto it = fs::directory_iterator(model_dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const fs::file_status st = it->symlink_status(ec);
    if (fs::is_regular_file(st) && own.count(temporary_base(name)))
      doomed.push_back(it->path());
    else if (fs::is_directory(st) && is_set_name(name) && manifest_read && name != keep)
      doomed.push_back(it->path());
  }
  for (const fs::path& p : doomed) {
    const uintmax_t bytes = bytes_under(p);
    remove_or_fail(p);
    out.removed.push_back(p);
    out.bytes += bytes;
  }
  return out;
}

std::string held_model_file(const fs::path& model_dir) {
  std::error_code ec;
  for (const char* name : {"model.json", "weights.pt", "checkpoint.pt", "train_state.json", kCheckpointManifest})
    if (fs::exists(fs::symlink_status(model_dir / name, ec))) return name;
  return "";
}

void remove_model_files(const fs::path& model_dir) {
  remove_or_fail(model_dir / "train_state.json");   // first: a folder without it and without a manifest has
  remove_or_fail(model_dir / kCheckpointManifest);  // nothing to resume
  std::error_code ec;
  std::vector<fs::path> sets;
  for (auto it = fs::directory_iterator(model_dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
    if (fs::is_directory(it->symlink_status(ec)) && is_set_name(it->path().filename().string()))
      sets.push_back(it->path());
  for (const fs::path& p : sets) remove_or_fail(p);
  for (const char* name : {"weights.pt", "model.json", "checkpoint.pt"}) remove_or_fail(model_dir / name);
}

MetricsKept keep_metrics_through(const std::string& text, int64_t step) {
  MetricsKept k;
  k.rewrite = !text.empty() && text.back() != '\n';
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) {
      k.rewrite = true;
      continue;
    }
    Json row;
    try {
      row = Json::parse(line);
    } catch (const Json::exception&) {
      // A row cut short by a kill, or a number beyond double's range (out_of_range, not parse_error: found by
      // fuzz_metrics).
      ++k.dropped;
      continue;
    }
    const auto s = row.is_object() ? row.find("step") : row.end();
    // A step beyond int64 (nlohmann's unsigned) would wrap to a negative one: dropped as after any step.
    if (!row.is_object() || s == row.end() || !s->is_number_integer() ||
        (s->is_number_unsigned() && s->get<uint64_t>() > static_cast<uint64_t>(INT64_MAX)) ||
        s->get<int64_t>() > step) {
      ++k.dropped;
      continue;
    }
    k.text += line + '\n';
  }
  if (k.dropped > 0) k.rewrite = true;
  return k;
}

int drop_metrics_after(const fs::path& metrics_file, int64_t step) {
  std::error_code ec;
  if (!fs::exists(metrics_file, ec)) return 0;
  const MetricsKept k = keep_metrics_through(read_file_text(metrics_file), step);
  if (k.rewrite) write_file_atomic(metrics_file, k.text);
  return k.dropped;
}

}  // namespace scr::training
