// SPDX-License-Identifier: BSD-3-Clause
// apflight-ulog: inspect a ULog file or export it to one CSV per topic (what the plots read).
//   apflight-ulog info FILE
//   apflight-ulog csv FILE OUTDIR [--topics a,b,c]
#include <CLI/CLI.hpp>

#include "cli/cli_parse.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "ulog/ulog_reader.hpp"

namespace {

bool read_all(const std::string& path, std::vector<uint8_t>* out) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return false;
  out->assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  using apflight::ulog::Reader;
  CLI::App app{"apflight ULog tool"};
  app.footer(
      "Exit status: 0 done, 2 bad input (an unreadable log, an unknown topic, an output folder "
      "that cannot be made).");
  apflight::cli::show_defaults(app);
  app.require_subcommand(1);
  std::string file, outdir, topics_csv;
  auto* info = app.add_subcommand("info", "print topics, sample counts and parameters");
  info->add_option("file", file)->required();
  auto* csv = app.add_subcommand("csv", "export one CSV per topic (timestamp in seconds first)");
  csv->add_option("file", file)->required();
  csv->add_option("outdir", outdir)->required();
  csv->add_option("--topics", topics_csv, "comma-separated topic names (default: all)");
  if (const int rc = apflight::cli::parse(app, argc, argv); rc != apflight::cli::kNotDone)
    return rc;

  std::vector<uint8_t> bytes;
  if (!read_all(file, &bytes)) {
    std::fprintf(stderr, "apflight-ulog: cannot read %s\n", file.c_str());
    return 2;
  }
  Reader r;
  std::string err;
  if (!r.parse(bytes.data(), bytes.size(), &err)) {
    std::fprintf(stderr, "apflight-ulog: %s: %s\n", file.c_str(), err.c_str());
    return 2;
  }
  std::map<uint16_t, std::size_t> counts;
  for (const auto& d : r.data()) ++counts[d.msg_id];

  if (*info) {
    std::printf("%-24s %8s %s\n", "topic", "samples", "fields");
    for (const auto& [id, sub] : r.subscriptions()) {
      std::printf("%-24s %8zu %zu\n", sub.message_name.c_str(), counts[id],
                  sub.format->fields.size());
    }
    std::printf("%zu parameters, %zu log messages, %u dropouts\n", r.parameters().size(),
                r.log_strings().size(), r.dropouts());
    for (const auto& l : r.log_strings()) {
      std::printf("  [%.3f s] %s\n", static_cast<double>(l.timestamp_us) * 1e-6, l.text.c_str());
    }
    return 0;
  }

  std::set<std::string> wanted;
  std::stringstream ss(topics_csv);
  for (std::string t; std::getline(ss, t, ',');) {
    if (!t.empty()) wanted.insert(t);
  }
  // A topic the log does not hold is an error, not an empty export.
  std::set<std::string> logged;
  for (const auto& [id, sub] : r.subscriptions()) logged.insert(sub.message_name);
  for (const std::string& t : wanted) {
    if (logged.count(t)) continue;
    std::string names;
    for (const std::string& n : logged) names += (names.empty() ? "" : ", ") + n;
    std::fprintf(stderr, "apflight-ulog: %s holds no topic '%s' (it holds: %s)\n", file.c_str(),
                 t.c_str(), names.c_str());
    return 2;
  }
  std::error_code ec;
  std::filesystem::create_directories(outdir, ec);
  if (ec) {
    std::fprintf(stderr, "apflight-ulog: cannot create %s: %s\n", outdir.c_str(),
                 ec.message().c_str());
    return 2;
  }
  for (const auto& [id, sub] : r.subscriptions()) {
    if (!wanted.empty() && !wanted.count(sub.message_name)) continue;
    const std::string path = outdir + "/" + sub.message_name + ".csv";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) {
      std::fprintf(stderr, "apflight-ulog: cannot write %s\n", path.c_str());
      return 2;
    }
    const auto& fields = sub.format->fields;
    std::fprintf(f, "t_s");
    for (std::size_t i = 1; i < fields.size(); ++i) {
      if (fields[i].type == "char") continue;
      if (fields[i].array_size == 0) {
        std::fprintf(f, ",%s", fields[i].name.c_str());
      } else {
        for (int k = 0; k < fields[i].array_size; ++k)
          std::fprintf(f, ",%s[%d]", fields[i].name.c_str(), k);
      }
    }
    std::fprintf(f, "\n");
    for (const auto& d : r.data()) {
      if (d.msg_id != id) continue;
      std::fprintf(f, "%.6f", r.value(d, fields[0]) * 1e-6);
      for (std::size_t i = 1; i < fields.size(); ++i) {
        if (fields[i].type == "char") continue;
        const int n = fields[i].array_size ? fields[i].array_size : 1;
        for (int k = 0; k < n; ++k) std::fprintf(f, ",%.9g", r.value(d, fields[i], k));
      }
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  return 0;
}
