// `aamopt run PIPELINE.json IN -o OUT`: the steps of a pipeline file
// (schema aamopt-pipeline/1, README.md "Pipelines").
#include "command.h"
#include "exit_codes.h"
#include "messages.h"
#include "plugins.h"
#include "session.h"

#include <aam/host/pipeline.h>

#include <aam/aamio.h>

#include <fmt/format.h>

#include <filesystem>
#include <memory>

namespace aam::cli {

namespace {

struct RunOptions {
  std::string pipeline;
  std::string in;
  OutputFlags output;
  bool strict_targets = false;
};

int run_run(const RunOptions& o) {
  std::string why;
  std::error_code ec;
  std::optional<std::string> text;
  if (std::filesystem::is_directory(o.pipeline, ec))
    why = "is a directory";
  else if (!(text = read_bytes(o.pipeline, &why)))
    why = "cannot read the file: " + why;
  if (!text) {
    print_error(o.pipeline, why);
    return kExitIoError;
  }
  const LoadedFilters& loaded = loaded_filters();
  host::PipelineError error;
  std::optional<host::Pipeline> pipeline = host::parse_pipeline(*text, loaded.registry, &error);
  if (!pipeline) {
    // note: a bad pipeline fails every asset alike, so it is a usage error
    // (2), never "invalid input" (1), which scripts read as a bad asset.
    if (error.line > 0)
      fmt::print(stderr, "{}:{}:{}: error: {}\n", o.pipeline, error.line, error.column, error.message);
    else
      print_error(o.pipeline, error.message);
    return kExitUsage;
  }
  SessionRequest request;
  request.command = "run";
  request.strict_targets = o.strict_targets;
  request.in = o.in;
  request.flags = o.output;
  request.output = pipeline->output;
  request.plan = std::move(static_cast<host::Plan&>(*pipeline));
  request.pipeline = o.pipeline;
  return run_session(request);
}

} // namespace

Command register_run(CLI::App& parent) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* app = parent.add_subcommand("run", "Run the filters of a pipeline file on an AAM file.");
  app->add_option("PIPELINE", options->pipeline, "Pipeline file (JSON, schema aamopt-pipeline/1)")
      ->required();
  app->add_option("IN", options->in, "Input AAM file (text or binary, any extension)")->required();
  OutputOptions out = add_output_options(app, options->output);
  app->add_flag("--strict-targets", options->strict_targets,
                "A level of the pipeline's LOD chain ending more than 10 % above its triangle target fails "
                "the run (exit 1, nothing written) instead of a warning");
  app->footer(
      std::string(
          "A pipeline lists filters and their parameters in order, and may say how to write\n"
          "the output (README.md, \"Pipelines\"):\n"
          "  {\"schema\": \"aamopt-pipeline/1\",\n"
          "   \"steps\": [{\"filter\": \"weld\", \"params\": {\"tolerance\": 0.01}},\n"
          "             {\"filter\": \"reorder\"}],\n"
          "   \"output\": {\"encoding\": \"binary\"}}\n"
          "and an LOD chain: \"lod\": {\"ratios\": [0.5, 0.25], \"reduce\": {\"filter\": \"simplify\"},\n"
          "\"finish\": [{\"filter\": \"normals\"}]} writes OUT_lod0.aam, OUT_lod1.aam (as optimize\n"
          "--simplify does; one ratio writes OUT).\n"
          "It is checked whole before IN is read; a pipeline that is not valid (bad JSON, an\n"
          "unknown key, filter or parameter, a value of the wrong type or out of range) is a\n"
          "usage error (exit 2): it would fail every asset alike. --binary, --text, --eol and\n"
          "--precision override the pipeline's \"output\".\n\n") +
      session_help() + report_help() +
      "\nExamples:\n"
      "  aamopt run data/pipelines/render-ready.json scene.aam -o scene-opt.aam\n"
      "  for f in assets/*.aam; do aamopt run p.json \"$f\" -o \"out/${f##*/}\" -q || echo \"$f\"; done");
  return {app, [options, out] {
            RunOptions o = *options;
            finish_output_flags(out, o.output);
            return run_run(o);
          }};
}

} // namespace aam::cli
