#include "batch.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cinttypes>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <new>
#include <system_error>
#include <thread>

#include "progress.h"

namespace batch {

namespace fs = std::filesystem;
using wavemesh::gltf::Json;

namespace {

constexpr const char* kProgram = "gltf-transcode";

constexpr const char* kUsage =
    "batch usage:\n"
    "  gltf-transcode encode IN... --out-dir DIR [--jobs N] [--format glb|gltf] [--json] [--quiet] [encode options]\n"
    "  gltf-transcode decode IN... --out-dir DIR [--jobs N] [--format glb|gltf] [--json] [--quiet] [decode options]\n"
    "      Every IN is a file or a folder, walked recursively for .gltf and .glb (encode: also\n"
    "      .obj .off .ply .stl). Each output goes to DIR under the input's path relative to the\n"
    "      folder given, as the single-file command would write it; relative image files are\n"
    "      copied beside the outputs.\n"
    "      --out-dir DIR      output folder (created when missing)\n"
    "      --jobs N           files processed in parallel (default: the number of cores); with\n"
    "                         more than one job, each uses one thread unless --threads says\n"
    "                         otherwise (one job: --threads' default, the number of cores)\n"
    "      --format F         glb or gltf (default: the input's; meshes become .glb)\n"
    "      --json             print one JSON report (per-file entries and totals) instead of lines\n"
    "      --quiet            no progress line on the terminal\n"
    "      Exit status 0 when every file succeeded, 1 when any failed, 2 on a usage error.\n";

struct UsageError {
  std::string message;
};

struct HelpWanted {};

struct Args {
  std::string verb;
  std::vector<std::string> inputs;
  std::string out_dir;
  int jobs = 0;        // 0: hardware concurrency
  std::string format;  // "", "glb" or "gltf"
  bool json = false;
  bool quiet = false;
  std::vector<std::string> options;  // forwarded to the single-file command
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool isGltfExtension(const std::string& ext) { return ext == ".gltf" || ext == ".glb"; }
bool isMeshExtension(const std::string& ext) { return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl"; }

bool accepted(const std::string& verb, const fs::path& path) {
  const std::string ext = lower(path.extension().string());
  return isGltfExtension(ext) || (verb == "encode" && isMeshExtension(ext));
}

Args parseArgs(int argc, char** argv, const Hooks& hooks) {
  std::vector<std::string> args(argv + 1, argv + argc);
  Args a;
  a.verb = args.at(0);
  bool optionsDone = false, outDirGiven = false, jobsGiven = false, formatGiven = false;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (optionsDone || arg.size() < 2 || arg[0] != '-') {
      a.inputs.push_back(arg);
      continue;
    }
    if (arg == "--") {
      optionsDone = true;
      continue;
    }
    if (arg == "--help" || arg == "-h") throw HelpWanted{};
    std::string name = arg, value;
    bool inlineValue = false;
    const size_t eq = arg.find('=');
    if (arg.compare(0, 2, "--") == 0 && eq != std::string::npos) {
      name = arg.substr(0, eq);
      value = arg.substr(eq + 1);
      inlineValue = true;
    }
    auto takeValue = [&]() {
      if (inlineValue) return value;
      if (i + 1 >= args.size()) throw UsageError{name + " needs a value"};
      return args[++i];
    };
    auto once = [&](bool* given) {
      if (*given) throw UsageError{name + " given twice"};
      *given = true;
    };
    auto noValue = [&]() {
      if (inlineValue) throw UsageError{name + " takes no value"};
    };
    if (name == "--out-dir") {
      once(&outDirGiven);
      a.out_dir = takeValue();
      if (a.out_dir.empty()) throw UsageError{"--out-dir needs a folder"};
    } else if (name == "--jobs") {
      once(&jobsGiven);
      const std::string text = takeValue();
      int n = 0;
      auto r = std::from_chars(text.data(), text.data() + text.size(), n, 10);
      if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || n < 1 || n > 1024)
        throw UsageError{"--jobs: '" + text + "' is not a number of jobs (1..1024)"};
      a.jobs = n;
    } else if (name == "--format") {
      once(&formatGiven);
      a.format = takeValue();
      if (a.format != "glb" && a.format != "gltf") throw UsageError{"--format: '" + a.format + "' is not glb or gltf"};
    } else if (name == "--json") {
      noValue();
      if (a.json) throw UsageError{"--json given twice"};
      a.json = true;
    } else if (name == "--quiet") {
      noValue();
      if (a.quiet) throw UsageError{"--quiet given twice"};
      a.quiet = true;
    } else {
      const int arity = hooks.option_arity(a.verb, name);
      if (arity < 0) throw UsageError{"unknown option '" + name + "' for " + a.verb};
      a.options.push_back(arg);
      if (arity > 0 && !inlineValue) {
        if (i + 1 >= args.size()) throw UsageError{name + " needs a value"};
        a.options.push_back(args[++i]);
      }
    }
  }
  if (a.inputs.empty()) throw UsageError{a.verb + " --out-dir takes at least one input file or folder"};
  // The options as the single-file command sees them (batch outputs are always glTF).
  std::vector<std::string> probe = {a.verb, "input.glb", "output." + (a.format.empty() ? std::string("glb") : a.format)};
  probe.insert(probe.end(), a.options.begin(), a.options.end());
  const std::string problem = hooks.check(probe);
  if (!problem.empty()) throw UsageError{problem};
  return a;
}

struct Task {
  std::string input;
  std::string output;
  std::string error;  // set: fails without being processed
};

// The output of `input`, found at `relative` below the folder given (or given directly).
std::string outputPath(const Args& a, const fs::path& relative) {
  const std::string ext = lower(relative.extension().string());
  std::string newExt = !a.format.empty() ? "." + a.format : isGltfExtension(ext) ? ext : std::string(".glb");
  fs::path out = fs::path(a.out_dir) / relative;
  out.replace_extension(newExt);
  return out.lexically_normal().string();
}

std::vector<Task> collectTasks(const Args& a) {
  std::vector<Task> tasks;
  std::error_code ec;
  const fs::path outDir = fs::weakly_canonical(fs::absolute(a.out_dir, ec), ec);
  for (const std::string& in : a.inputs) {
    const fs::file_status st = fs::status(in, ec);
    if (fs::is_directory(st)) {
      std::vector<fs::path> found;
      fs::recursive_directory_iterator it(in, fs::directory_options::skip_permission_denied, ec), end;
      if (ec) {
        tasks.push_back({in, "", "cannot read the folder: " + ec.message()});
        continue;
      }
      for (; it != end; it.increment(ec)) {
        if (ec) {
          tasks.push_back({in, "", "cannot read the folder: " + ec.message()});
          break;
        }
        std::error_code e2;
        if (it->is_directory(e2)) {
          // Never walk into the output folder (outputs of an earlier run are not inputs).
          if (fs::weakly_canonical(fs::absolute(it->path(), e2), e2) == outDir) it.disable_recursion_pending();
          continue;
        }
        if (it->is_regular_file(e2) && accepted(a.verb, it->path())) found.push_back(it->path());
      }
      std::sort(found.begin(), found.end());
      for (const fs::path& p : found) tasks.push_back({p.string(), outputPath(a, p.lexically_relative(in)), ""});
    } else if (fs::is_regular_file(st)) {
      if (!accepted(a.verb, in)) {
        tasks.push_back({in, "", a.verb == "encode" ? "not a glTF asset (.gltf .glb) nor a mesh file (.obj .off .ply .stl)"
                                                    : "not a glTF asset (.gltf .glb)"});
      } else {
        tasks.push_back({in, outputPath(a, fs::path(in).filename()), ""});
      }
    } else {
      tasks.push_back({in, "", fs::exists(st) ? "not a file or folder" : "no such file or folder"});
    }
  }
  // Two inputs with one output, or an output that would replace its input: those fail.
  std::map<std::string, std::string> owner;
  for (Task& t : tasks) {
    if (!t.error.empty()) continue;
    const std::string key = fs::weakly_canonical(fs::absolute(t.output, ec), ec).string();
    auto [it, fresh] = owner.emplace(key, t.input);
    if (!fresh) {
      t.error = "same output " + t.output + " as " + it->second;
    } else if (fs::exists(t.output, ec) && fs::equivalent(t.input, t.output, ec)) {
      t.error = "the output would replace the input";
    }
  }
  return tasks;
}

struct Outcome {
  FileResult result;
  double seconds = 0;
};

std::string ratioText(uint64_t in, uint64_t out) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", in ? static_cast<double>(out) / static_cast<double>(in) : 0.0);
  return buf;
}

std::string lineFor(const Task& t, const Outcome& o) {
  std::string text;
  char buf[128];
  if (o.result.ok) {
    std::snprintf(buf, sizeof buf, ": %" PRIu64 " -> %" PRIu64 " bytes (%s), %.2f s\n", o.result.bytes_in, o.result.bytes_out,
                  ratioText(o.result.bytes_in, o.result.bytes_out).c_str(), o.seconds);
    text = t.input + " -> " + t.output + buf;
  } else {
    text = t.input + ": error: " + o.result.error + "\n";
  }
  for (const std::string& w : o.result.warnings) text += "  warning: " + w + "\n";
  return text;
}

// %XX escapes of a URI (glTF URIs are percent-encoded); false on a malformed escape.
bool percentDecode(const std::string& uri, std::string* out) {
  out->clear();
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] != '%') {
      out->push_back(uri[i]);
      continue;
    }
    if (i + 2 >= uri.size() || !std::isxdigit(static_cast<unsigned char>(uri[i + 1])) ||
        !std::isxdigit(static_cast<unsigned char>(uri[i + 2])))
      return false;
    out->push_back(static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16)));
    i += 2;
  }
  return true;
}

bool hasScheme(const std::string& uri) {
  for (char c : uri) {
    if (c == ':') return true;
    if (c == '/' || c == '?' || c == '#') return false;
  }
  return false;
}

}  // namespace

ImageCopier::Plan ImageCopier::prepare(wavemesh::gltf::Asset* asset, const std::string& output) const {
  Plan plan;
  auto images = asset->json.find("images");
  if (images == asset->json.end() || !images->is_array()) return plan;
  const fs::path from = asset->base_dir.empty() ? fs::path(".") : fs::path(asset->base_dir);
  const fs::path toDir = fs::path(output).parent_path();
  for (const Json& image : *images) {
    if (!image.is_object() || !image.contains("uri") || !image["uri"].is_string()) continue;
    const std::string uri = image["uri"].get<std::string>();
    if (uri.empty() || uri.compare(0, 5, "data:") == 0 || hasScheme(uri) || uri[0] == '/') continue;
    std::string decoded;
    const fs::path relative = percentDecode(uri, &decoded) ? fs::path(decoded).lexically_normal() : fs::path();
    if (relative.empty() || relative.is_absolute() || *relative.begin() == "..") {
      plan.copies.clear();
      plan.warning = "image URI '" + uri + "' does not name a file below the asset's folder; images not copied, their URIs point at the input's folder";
      return plan;
    }
    std::error_code ec;
    const fs::path source = from / relative;
    if (fs::is_regular_file(source, ec)) {
      plan.copies.emplace_back(source.string(), (toDir / relative).string());
    } else {
      // Kept as it is, as missing beside the output as beside the input.
      plan.warning += std::string(plan.warning.empty() ? "" : "; ") + "image " + source.string() + " not found, not copied";
    }
  }
  asset->base_dir = toDir.string();
  return plan;
}

bool ImageCopier::commit(const Plan& plan, std::string* error) {
  static std::atomic<uint64_t> counter{0};
  for (const auto& [source, destination] : plan.copies) {
    std::error_code ec;
    const std::string key = fs::weakly_canonical(fs::absolute(destination, ec), ec).string();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!done_.insert(key).second) continue;
    }
    if (fs::exists(destination, ec) && fs::equivalent(source, destination, ec)) continue;
    const std::string temp = destination + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    fs::create_directories(fs::path(destination).parent_path(), ec);
    if (!ec) fs::copy_file(source, temp, fs::copy_options::overwrite_existing, ec);
    if (!ec) fs::rename(temp, destination, ec);
    if (ec) {
      std::error_code ignored;
      fs::remove(temp, ignored);
      std::lock_guard<std::mutex> lock(mutex_);
      done_.erase(key);
      *error = "cannot copy the image " + source + " to " + destination + ": " + ec.message();
      return false;
    }
  }
  return true;
}

bool isBatchCommand(int argc, char** argv) {
  if (argc < 2) return false;
  const std::string verb = argv[1];
  if (verb != "encode" && verb != "decode") return false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a == "--out-dir" || a.compare(0, 10, "--out-dir=") == 0) return true;
  }
  return false;
}

int runBatch(int argc, char** argv, const Hooks& hooks) {
  Args a;
  try {
    a = parseArgs(argc, argv, hooks);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: %s\n%s", kProgram, e.message.c_str(), kUsage);
    return 2;
  } catch (const HelpWanted&) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  const auto start = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(a.out_dir, ec);
  if (ec || !fs::is_directory(a.out_dir, ec)) {
    std::fprintf(stderr, "%s: error: cannot create the output folder %s: %s\n", kProgram, a.out_dir.c_str(),
                 ec ? ec.message().c_str() : "not a folder");
    return 1;
  }
  const std::vector<Task> tasks = collectTasks(a);
  if (tasks.empty()) {
    std::fprintf(stderr, "%s: error: no input files (%s) found\n", kProgram,
                 a.verb == "encode" ? ".gltf .glb .obj .off .ply .stl" : ".gltf .glb");
    return 1;
  }
  unsigned jobs = a.jobs > 0 ? static_cast<unsigned>(a.jobs) : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<size_t>(jobs, tasks.size()));
  // The jobs already keep the cores busy: without --threads, one thread each.
  bool threadsGiven = false;
  for (const std::string& o : a.options) threadsGiven = threadsGiven || o == "--threads" || o.compare(0, 10, "--threads=") == 0;
  std::vector<std::string> fileOptions = a.options;
  if (jobs > 1 && !threadsGiven) fileOptions.insert(fileOptions.end(), {"--threads", "1"});

  // Biggest inputs first: the pool ends sooner when the long files do not come last.
  std::vector<size_t> order(tasks.size());
  std::vector<uintmax_t> sizes(tasks.size(), 0);
  for (size_t i = 0; i < tasks.size(); ++i) {
    order[i] = i;
    std::error_code e;
    const uintmax_t n = tasks[i].error.empty() ? fs::file_size(tasks[i].input, e) : 0;
    sizes[i] = e ? 0 : n;
  }
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return sizes[x] > sizes[y]; });

  std::vector<Outcome> outcomes(tasks.size());
  ImageCopier images;
  std::mutex printing;  // one file's lines at a time, and the progress line between them
  transcode::ProgressLine progress("files", !a.quiet);
  size_t done = 0;
  std::atomic<size_t> next{0};

  auto processOne = [&](const Task& t) {
    FileResult r;
    if (!t.error.empty()) {
      r.error = t.error;
      return r;
    }
    try {
      std::error_code e;
      const fs::path parent = fs::path(t.output).parent_path();
      if (!parent.empty()) fs::create_directories(parent, e);
      if (e) {
        r.error = "cannot create the folder " + parent.string() + ": " + e.message();
        return r;
      }
      std::vector<std::string> args = {a.verb, t.input, t.output};
      args.insert(args.end(), fileOptions.begin(), fileOptions.end());
      r = hooks.process(args, &images);
    } catch (const std::bad_alloc&) {
      r = FileResult();
      r.error = "out of memory";
    } catch (const std::exception& e) {
      r = FileResult();
      r.error = e.what();
    } catch (...) {
      r = FileResult();
      r.error = "unexpected failure";
    }
    return r;
  };
  auto worker = [&]() {
    for (size_t k; (k = next++) < tasks.size();) {
      const size_t i = order[k];
      const auto t0 = std::chrono::steady_clock::now();
      Outcome o;
      o.result = processOne(tasks[i]);
      o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::lock_guard<std::mutex> lock(printing);
      outcomes[i] = o;
      ++done;
      progress.clear();
      if (!a.json) {
        std::fputs(lineFor(tasks[i], o).c_str(), stdout);
        std::fflush(stdout);
      }
      progress.count(done, tasks.size());
    }
  };
  {
    std::lock_guard<std::mutex> lock(printing);
    progress.count(0, tasks.size());
  }
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < jobs; ++k) pool.emplace_back(worker);
  worker();
  for (std::thread& th : pool) th.join();
  progress.clear();

  size_t succeeded = 0;
  uint64_t bytesIn = 0, bytesOut = 0;
  for (const Outcome& o : outcomes) {
    if (!o.result.ok) continue;
    ++succeeded;
    bytesIn += o.result.bytes_in;
    bytesOut += o.result.bytes_out;
  }
  const size_t failed = tasks.size() - succeeded;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (a.json) {
    Json report = {{"verb", a.verb}, {"out_dir", a.out_dir}, {"jobs", jobs}, {"files", Json::array()}};
    for (size_t i = 0; i < tasks.size(); ++i) {
      const FileResult& r = outcomes[i].result;
      Json f = {{"input", tasks[i].input}, {"output", tasks[i].output}, {"ok", r.ok}};
      if (r.ok) {
        f["bytes_in"] = r.bytes_in;
        f["bytes_out"] = r.bytes_out;
        f["ratio"] = r.bytes_in ? static_cast<double>(r.bytes_out) / static_cast<double>(r.bytes_in) : 0.0;
        f["written"] = r.written;
      } else {
        f["error"] = r.error;
      }
      f["seconds"] = outcomes[i].seconds;
      f["warnings"] = r.warnings;
      report["files"].push_back(std::move(f));
    }
    report["totals"] = {{"files", tasks.size()}, {"succeeded", succeeded}, {"failed", failed},
                        {"bytes_in", bytesIn},   {"bytes_out", bytesOut},  {"seconds", seconds}};
    std::printf("%s\n", report.dump(2).c_str());
  } else {
    std::printf("%zu files: %zu succeeded, %zu failed; %" PRIu64 " -> %" PRIu64 " bytes (%s) over the files that succeeded; %.2f s with %u jobs\n",
                tasks.size(), succeeded, failed, bytesIn, bytesOut, ratioText(bytesIn, bytesOut).c_str(), seconds, jobs);
  }
  if (std::fflush(stdout) != 0) {
    std::fprintf(stderr, "%s: error: cannot write to standard output\n", kProgram);
    return 1;
  }
  return failed ? 1 : 0;
}

}  // namespace batch
