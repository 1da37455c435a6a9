#include "bench/jobs/shard.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>
#include <tuple>

#include "bench/results/atomic_output.hpp"
#include "bench/results/folder_lock.hpp"
#include "bench/report/html_report.hpp"
#include "bench/jobs/job.hpp"
#include "bench/jobs/resume.hpp"
#include "bench/results/results_io.hpp"
#include "bench/engine/scenario_catalog.hpp"

namespace seatbench::bench {

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used_k = 0, used_n = 0;
    s.index = std::stoi(text.substr(0, slash), &used_k);
    s.count = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard " + text + ": expected K/N, e.g. 0/4");
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) {
    throw std::invalid_argument("--shard " + text + ": expected K/N with 0 <= K < N");
  }
  return s;
}

void ApplyShard(MatrixDefinition& m, const Shard& shard) {
  for (auto& b : m.blocks) {
    b.shard_index = shard.index;
    b.shard_count = shard.count;
  }
}

std::vector<std::string> MatrixControllerOrder(const MatrixDefinition& m) {
  std::vector<std::string> out;
  auto add = [&](const std::string& c) {
    if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  };
  for (const auto& b : m.blocks) {
    if (std::find(b.controllers.begin(), b.controllers.end(), "passive") == b.controllers.end()) add("passive");
    for (const auto& c : b.controllers) add(c);
  }
  return out;
}

Json ShardJson(const Config& config, const MatrixDefinition& m, const Shard& shard,
               const std::vector<RunRecord>& records) {
  Json j;
  j["index"] = shard.index;
  j["count"] = shard.count;
  Json block_groups = Json::array();
  for (const auto& b : m.blocks) {
    int n = 0;
    for (const auto& s : b.scenarios) n += IsRandom(config.Scenario(s)) ? b.repetitions : 1;
    block_groups.push_back(n);
  }
  j["block_groups"] = block_groups;
  Json groups = Json::array();
  for (std::size_t i = 0; i < records.size();) {
    std::size_t k = i;
    while (k < records.size() && records[k].block == records[i].block && records[k].group == records[i].group) ++k;
    groups.push_back({{"block", records[i].block}, {"group", records[i].group}, {"runs", k - i}});
    i = k;
  }
  j["groups"] = groups;
  return j;
}

Json MergeShardSummaries(const std::vector<Json>& summaries, const std::vector<std::string>& sources,
                         std::vector<int>* run_blocks) {
  if (summaries.empty()) throw std::invalid_argument("merge: no shard given");
  auto fail = [&](std::size_t i, const std::string& what) {
    throw std::invalid_argument("merge: " + sources.at(i) + ": " + what);
  };
  int count = 0;
  Json block_groups;
  std::vector<bool> seen_index;
  // (block, group) → the group's runs
  std::map<std::pair<int, int>, Json> groups;
  for (std::size_t i = 0; i < summaries.size(); ++i) {
    const Json& s = summaries[i];
    if (!s.contains("shard")) fail(i, "not a shard summary (no \"shard\"; run with --shard K/N)");
    if (!s.value("complete", true)) fail(i, "an interrupted shard (\"complete\": false); finish it with `seatbench run --resume`");
    const Json& sh = s.at("shard");
    if (i == 0) {
      count = sh.at("count").get<int>();
      block_groups = sh.at("block_groups");
      seen_index.assign(static_cast<std::size_t>(count), false);
    } else {
      if (sh.at("count").get<int>() != count) fail(i, "shard count differs from " + sources[0]);
      if (sh.at("block_groups") != block_groups) fail(i, "matrix differs from " + sources[0]);
      if (s.at("parameters") != summaries[0].at("parameters")) fail(i, "parameters differ from " + sources[0]);
      if (s.at("schema_version") != summaries[0].at("schema_version")) fail(i, "schema differs from " + sources[0]);
    }
    const int index = sh.at("index").get<int>();
    if (index < 0 || index >= count) fail(i, "shard index out of range");
    if (seen_index[static_cast<std::size_t>(index)]) fail(i, "shard " + std::to_string(index) + " given twice");
    seen_index[static_cast<std::size_t>(index)] = true;
    const Json& runs = s.at("runs");
    std::size_t pos = 0;
    for (const auto& g : sh.at("groups")) {
      const auto key = std::make_pair(g.at("block").get<int>(), g.at("group").get<int>());
      const auto n = g.at("runs").get<std::size_t>();
      if (key.second % count != index) fail(i, "group does not belong to this shard");
      if (pos + n > runs.size()) fail(i, "fewer runs than its groups list");
      Json slice = Json::array();
      for (std::size_t r = 0; r < n; ++r) slice.push_back(runs[pos + r]);
      pos += n;
      if (!groups.emplace(key, std::move(slice)).second) fail(i, "group given twice");
    }
    if (pos != runs.size()) fail(i, "more runs than its groups list");
  }
  for (int k = 0; k < count; ++k) {
    if (!seen_index[static_cast<std::size_t>(k)]) {
      throw std::invalid_argument("merge: shard " + std::to_string(k) + "/" + std::to_string(count) + " is missing");
    }
  }
  std::size_t expected = 0;
  for (const auto& n : block_groups) expected += n.get<std::size_t>();
  if (groups.size() != expected) {
    throw std::invalid_argument("merge: " + std::to_string(groups.size()) + " road instances, the matrix has " +
                                std::to_string(expected));
  }
  Json out = summaries[0];
  out.erase("shard");
  out["runs"] = Json::array();
  Json failed = Json::array();
  for (auto& [key, runs] : groups) {
    for (auto& r : runs) {
      if (r.at("status") != "ok") {
        failed.push_back(RunKey{r.at("scenario"), r.at("controller"), r.at("layer"), r.at("repetition"), r.at("seed")}.Label());
      }
      out["runs"].push_back(std::move(r));
      if (run_blocks != nullptr) run_blocks->push_back(key.first);
    }
  }
  if (out.contains("failed_runs")) out["failed_runs"] = failed;
  return out;
}

std::vector<RunRecord> ReportRecords(const ResultsDoc& doc) {
  // each (scenario, layer) of the blocks listed (every block since 1.5; before, those with
  // parameters of their own, which list no layers: every layer); a run two blocks share is
  // the earlier block's
  std::map<std::pair<std::string, std::string>, int> own;
  for (const Json& b : doc.blocks) {
    const Json layers = b.value("layers", Json::array({""}));
    for (const Json& s : b.value("scenarios", Json::array())) {
      for (const Json& layer : layers) own.try_emplace({s.get<std::string>(), layer.get<std::string>()}, b.at("block").get<int>());
    }
  }
  std::vector<RunRecord> records;
  for (const RunResult& r : doc.runs) {
    RunRecord out;
    out.controller = r.key.controller;
    out.scenario = r.key.scenario;
    if (!plant::EnumFromString(r.key.layer, out.layer)) {
      throw std::invalid_argument(doc.source + ": run " + r.key.Label() + ": unknown layer '" + r.key.layer + "'");
    }
    out.repetition = r.key.repetition;
    out.seed = r.key.seed;
    auto it = own.find({r.key.scenario, r.key.layer});
    if (it == own.end()) it = own.find({r.key.scenario, ""});
    out.block = it == own.end() ? 0 : it->second;
    records.push_back(WithResult(std::move(out), r));
  }
  return records;
}

Config ReportSettings(const Json& parameters) {
  Json j;
  for (const char* section : {"simulation", "analysis"}) {
    for (const auto& [key, field] : parameters.at(section).items()) j[section][key] = field.at("value");
  }
  j["seed"] = parameters.at("seed");
  return ParseConfig(j, Config{}, ParamOrigin{plant::Provenance::kAssumed, "merged summary.json"},
                     "summary.json $.parameters");
}

std::vector<HeadlineBlock> ReportBlocks(const Config& settings, const ResultsDoc& doc,
                                        const std::vector<RunRecord>& records) {
  MatrixDefinition blocks;
  for (const RunRecord& r : records) {
    if (r.block >= static_cast<int>(blocks.blocks.size())) blocks.blocks.resize(static_cast<std::size_t>(r.block) + 1);
  }
  blocks.block_names = BlockNames(doc);
  blocks.block_names.resize(blocks.blocks.size());
  for (const Json& b : doc.blocks) {
    const auto i = b.at("block").get<std::size_t>();
    if (i >= blocks.blocks.size()) continue;
    blocks.blocks[i].preset = b.at("preset").get<std::string>();
    blocks.blocks[i].parameters = b.at("parameters");
  }
  return HeadlineBlocks(settings, blocks);
}

std::vector<std::string> BlockNames(const ResultsDoc& doc) {
  std::vector<std::string> names;
  for (const Json& b : doc.blocks) {
    const auto i = b.at("block").get<std::size_t>();
    if (i >= names.size()) names.resize(i + 1);
    names[i] = b.value("name", "");
  }
  return names;
}

std::size_t MergeShardDirs(const std::vector<std::string>& dirs, const std::string& out_dir) {
  namespace fs = std::filesystem;
  // the merged folder replaces --out whole: it may not be, hold or lie inside a shard
  const fs::path out = fs::weakly_canonical(fs::absolute(out_dir));
  const auto inside = [](const fs::path& a, const fs::path& b) {  // a is b or below it
    return std::mismatch(a.begin(), a.end(), b.begin(), b.end()).second == b.end();
  };
  for (const auto& dir : dirs) {
    const fs::path shard = fs::weakly_canonical(fs::absolute(dir));
    if (inside(out, shard) || inside(shard, out)) {
      const char* where = out == shard ? "the shard folder " : inside(out, shard) ? "inside the shard folder "
                                                                                    : "a folder holding the shard ";
      throw std::invalid_argument("--out " + out_dir + " is " + where + dir +
                                  ": writing it would replace the shard's results; choose another --out");
    }
  }
  CheckResultsDirReplaceable(out_dir);
  // one writer per folder
  std::string took_over;
  const FolderLock lock(out_dir, ProcessCommandLine(), &took_over);
  if (!took_over.empty()) std::cerr << took_over << "\n";
  std::vector<Json> summaries;
  std::vector<std::string> sources;
  std::map<std::string, std::string> files;
  for (const auto& dir : dirs) {
    const std::string path = (fs::path(dir) / "summary.json").string();
    LoadResultsFile(path);  // strict schema check
    summaries.push_back(ParseJsonText(ReadTextFile(path), path));
    sources.push_back(path);
    for (const char* sub : {"runs", "series"}) {
      const fs::path folder = fs::path(dir) / sub;
      if (!fs::is_directory(folder)) continue;
      for (const auto& e : fs::directory_iterator(folder)) {
        if (!e.is_regular_file()) continue;
        files[std::string(sub) + "/" + e.path().filename().string()] = ReadTextFile(e.path().string());
      }
    }
  }
  std::vector<int> run_blocks;
  Json merged = MergeShardSummaries(summaries, sources, &run_blocks);
  // tables.md and report.html as the unsharded run writes them, from the merged runs (no
  // figures: those need the time series of the runs)
  const ResultsDoc doc = ParseResults(merged, out_dir + "/summary.json");
  const std::string title = "seatbench merge: " + std::to_string(dirs.size()) + " shard(s)";
  // the blocks as the shards tell them: their indices, names and own parameters
  const Config settings = ReportSettings(doc.parameters);
  std::vector<RunRecord> records = ReportRecords(doc);
  for (std::size_t i = 0; i < records.size() && i < run_blocks.size(); ++i) records[i].block = run_blocks[i];
  // the frontiers and passive seats of all the shards' runs (each shard's own hold only its roads)
  SetDerivedSummaryFields(merged, records);
  files["summary.json"] = merged.dump(2) + "\n";
  const std::vector<std::string> names = BlockNames(doc);
  files["metrics.csv"] = MetricsCsv(records, names);
  files["runs.csv"] = RunsCsv(records, names);
  MatrixReport report = MakeMatrixReport(settings, records, {}, title, 1, ReportBlocks(settings, doc, records));
  files.merge(report.files);
  WriteResultsDir(out_dir, files);
  // the job's headline, as the unsharded run prints it (the latency line from the shards' timings)
  std::cout << report.text;
  return merged.at("runs").size();
}

}  // namespace seatbench::bench
