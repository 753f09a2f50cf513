// The command lines of the subcommands that run in the mapping module (mapping_commands.cpp): registered in the
// `strata` program itself, so that --help lists them and bad usage is caught without loading the module.
#include "place_commands.h"
#include "run_command.h"
#include "simulate_command.h"
#include "view_command.h"

namespace strata::cli {

void addSimulateCommand(CLI::App& app, SimulateArguments& args) {
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Generate a synthetic dataset from a scene (small, office, tower, dynamic, or a YAML file)");
  cmd->add_option("scene", args.scene, "Built-in scene name or scene YAML file")->required();
  cmd->add_option("-o,--output", args.output, "Dataset directory to write");
  cmd->add_option("--seed", args.seed, "Override the scene's seed");
  cmd->add_flag("--render", args.render, "Also write a floor plan PNG per floor into the output directory");
  cmd->add_flag("--print-scene", args.print_scene, "Print the built-in scene's YAML and exit");
  cmd->add_flag("--json", args.json, "Print one JSON summary object as the last line of standard output");
}

void addRunCommand(CLI::App& app, RunArguments& args) {
  CLI::App* cmd = app.add_subcommand(
      "run", "Run the mapper on a scene (small, office, tower, dynamic, SCENE.yaml) or a dataset directory");
  cmd->add_option("input", args.input, "Built-in scene, scene YAML file or dataset directory")->required();
  cmd->add_option("-o,--output", args.output, "Directory for the estimated trajectory and map");
  cmd->add_option("--layers", args.layers, "What the mapper uses: odometry, planes, or full (planes and floors)")
      ->check(CLI::IsMember({"odometry", "planes", "full"}));
  cmd->add_option("--loops", args.loops, "Loop closure from the camera features: on or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--loop-validation", args.loop_validation,
                  "Check each loop against the odometry and the other loops (GNC) and switch off those they "
                  "contradict: on or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--inject-wrong-loops", args.wrong_loops,
                  "Test switch: add wrong loops (random keyframes, random relative poses) as this share of all loops")
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--wrong-loop-seed", args.wrong_loop_seed, "Seed of the injected wrong loops");
  cmd->add_option("--sensor-fault", args.sensor_faults,
                  "Test switch, repeatable: inject a sensor fault over keyframes FIRST .. FIRST + COUNT - 1, as "
                  "KIND@FIRST[+COUNT], KIND one of dropped_scans, dropped_camera_frames, odometry_spike, stuck_lidar, "
                  "non_finite_points, duplicated_timestamps, backward_timestamps, silent_detector");
  cmd->add_option("--loop-delay", args.loop_delay,
                  "Keyframes between a keyframe and its loop entering the map: its verification runs on a worker "
                  "thread meanwhile (default 10; 0: inline, on the keyframe's own time)")
      ->check(CLI::Range(0, 1000));
  cmd->add_option(
      "--vocab", args.vocabulary,
      "Vocabulary for loop closure (strata vocab train); default: one trained on another simulated building");
  cmd->add_option("--association", args.association,
                  "Object data association: dp (Dirichlet process), nearest (nearest-neighbour gating) or none")
      ->check(CLI::IsMember({"dp", "nearest", "none"}));
  cmd->add_option("--semantic-weights", args.semantic_weights,
                  "Weigh camera observations by how likely they lie on a person: on, off, or truth (the simulator's "
                  "ground truth as the probabilities, as a perfect segmentation would give them)")
      ->check(CLI::IsMember({"on", "off", "truth"}));
  cmd->add_option("--landmarks", args.landmarks,
                  "Landmarks from the loop closer's feature tracks in the map: on or off")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_flag("--json", args.json, "Print one JSON summary object as the last line of standard output");
}

void addPlaceCommands(CLI::App& app, VocabArguments& vocab, LoopsArguments& loops) {
  CLI::App* v = app.add_subcommand("vocab", "Visual vocabularies");
  v->require_subcommand(1);
  CLI::App* train = v->add_subcommand(
      "train", "Train a vocabulary (k-means over SIFT, k-majority over ORB) from images or folders of images");
  train->add_option("inputs", vocab.inputs, "Images or folders of images")->required();
  train->add_option("-o,--output", vocab.output, "Vocabulary file to write")->required();
  train->add_option("--words", vocab.words, "Number of words")->check(CLI::Range(2, 10000000));
  train->add_option("--iterations", vocab.iterations, "k-means (Lloyd) iterations")->check(CLI::Range(1, 1000));
  train->add_option("--descriptor", vocab.descriptor, "Descriptor: sift (float, k-means) or orb (binary, k-majority)")
      ->check(CLI::IsMember({"sift", "orb"}));
  train->add_option("--max-features", vocab.max_features, "Features per image at most");
  train->add_option("--seed", vocab.seed, "k-means++ seed");
  CLI::App* l = app.add_subcommand("loops", "Detect loop closures over a folder of images taken as a camera sequence");
  l->add_option("images", loops.images, "Folder of images, in natural name order")->required();
  l->add_option("--vocab", loops.vocabulary, "Vocabulary file (strata vocab train)")->required();
  l->add_flag("--json", loops.json, "One JSON object per accepted loop");
  l->add_option("--exclude-recent", loops.exclude_recent, "The last frames are never loop candidates");
  l->add_option("--consistency", loops.consistency, "Frames in a row that must close the same loop");
  l->add_option("--min-inliers", loops.min_inliers, "Geometric inliers (essential matrix) to accept a loop");
}

void addViewCommand(CLI::App& app, ViewArguments& args) {
  CLI::App* cmd = app.add_subcommand(
      "view", "Write a 3-D viewer page (one self-contained HTML file) of a map directory or a scene-graph JSON file");
  cmd->add_option("map", args.input, "Map directory (strata run -o) or scene-graph JSON file")->required();
  cmd->add_option("-o,--output", args.output, "Page to write (default: MAP_DIR/view.html, or FILE.html)");
  cmd->add_option("--truth", args.truth,
                  "Ground truth to overlay: a dataset directory or its groundtruth folder (default: "
                  "MAP_DIR/groundtruth when present)");
  cmd->add_flag("--open", args.open, "Open the page in the desktop's browser");
}

}  // namespace strata::cli
