// seatbench merge: shard outputs of `seatbench run --shard K/N` into one results folder.
#include <iostream>
#include <memory>

#include "bench/cli/cli.hpp"
#include "bench/jobs/shard.hpp"

namespace seatbench::bench {

CliCommand AddMergeCommand(CLI::App& app) {
  struct State {
    std::vector<std::string> dirs;
    std::string out_dir = "results/out/merged";
  };
  auto st = std::make_shared<State>();
  CLI::App* merge = app.add_subcommand(
      "merge", "Combine the results folders of `seatbench run --shard K/N` (all N shards, any order) "
               "into one summary.json identical to an unsharded run's (same runs, metrics and order), "
               "the shards' runs/ and series/ files, and tables.md and report.html as the unsharded run "
               "writes them (the report without figures).");
  merge->add_option("dirs", st->dirs, "shard results folders")->required()->check(CLI::ExistingDirectory);
  merge->add_option("--out", st->out_dir, "merged results folder (replaced atomically)")->capture_default_str();
  return {merge, [st] {
            const std::size_t runs = MergeShardDirs(st->dirs, st->out_dir);
            std::cerr << "merged " << st->dirs.size() << " shard(s), " << runs << " runs, into " << st->out_dir
                      << "\n";
            return 0;
          }};
}

}  // namespace seatbench::bench
