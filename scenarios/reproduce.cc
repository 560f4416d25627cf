#include <s4c/scenarios/reproduce.h>

#include <s4c/controller/io/atomic_file.h>
#include <s4c/scenarios/claims.h>
#include <s4c/scenarios/config.h>
#include <s4c/scenarios/door_study.h>
#include <s4c/scenarios/evaluation.h>
#include <s4c/scenarios/format.h>
#include <s4c/scenarios/identification_report.h>
#include <s4c/scenarios/jobs.h>
#include <s4c/scenarios/parameter_file.h>
#include <s4c/scenarios/progress.h>
#include <s4c/scenarios/settings.h>

#include <nlohmann/json.hpp>


#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace s4c::scenarios {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::vector<std::string> kParts{"identify", "evaluate", "door", "sweep"};

// A part's metrics and whether this run made them.
struct Part {
  json metrics;        // null: no data
  bool this_run = false;
  std::string file;    // relative to the results folder
};

json ReadJson(const fs::path& file) {
  if (!fs::exists(file)) return json();
  try {
    return json::parse(std::ifstream(file));
  } catch (const json::exception&) {
    return json();
  }
}

Part Earlier(const fs::path& root, const std::string& file) {
  Part p;
  p.file = file;
  p.metrics = ReadJson(root / file);
  return p;
}

// Both arms with the model terms of each of `term_sets`: parameter files into `params`, the
// report of term set i into dirs[i]; returns each report's metrics. The identifications run as
// jobs on `workers` threads, each in a World of its own. The excitation optimizer and the
// feasible estimate stop on their evaluation counts long before their wall-time budgets (45 s
// and 10 s, against 1-2 s taken), so the results do not depend on the number of workers; the
// reports give each optimizer's evaluations and seconds.
std::vector<json> Identify(const std::vector<std::string>& term_sets, const fs::path& params,
                           const std::vector<fs::path>& dirs, const std::string& step, int workers) {
  const std::vector<std::string> arms{"leader", "follower"};
  std::vector<std::string> names;
  for (const auto& terms : term_sets)
    for (const auto& arm : arms) names.push_back(terms + " " + arm);
  std::vector<IdentificationResult> results(names.size());
  std::vector<int> all(names.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  Progress progress(step);
  RunJobs(
      names, all, workers,
      [&](int i) {
        IdentificationConfig c;
        c.scene = "scenes/teleop.yaml";
        c.arm = arms[i % arms.size()];
        c.regressor = ParseRegressorOptions(term_sets[i / arms.size()]);
        results[i] = RunIdentification(c);
      },
      progress.Steps());
  progress.Finish();
  std::vector<json> metrics;
  for (std::size_t t = 0; t < term_sets.size(); ++t) {
    std::vector<IdentificationResult> set;
    std::vector<std::string> files;
    for (std::size_t a = 0; a < arms.size(); ++a) {
      const IdentificationResult& r = results[t * arms.size() + a];
      const std::string suffix = r.regressor_options.coulomb ? "_coulomb" : "";
      const std::string file = (params / (arms[a] + suffix + ".yaml")).string();
      WriteParameterFile(file, r);
      files.push_back(file);
      set.push_back(r);
    }
    const std::string note = WriteIdentificationReport(dirs[t].string(), set, files);
    if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
    metrics.push_back(ReadJson(dirs[t] / "metrics.json"));
  }
  return metrics;
}

std::string Provenance(const Part& p) {
  return p.this_run ? "" : " (from an earlier run: `" + p.file + "`)";
}

}  // namespace

int Reproduce(const ReproduceOptions& o) {
  const std::vector<std::string> steps = SplitList(o.only);
  for (const auto& s : steps)
    if (std::find(kParts.begin(), kParts.end(), s) == kParts.end())
      throw ConfigError("--only: expected identify, evaluate, door and/or sweep, found '" + s + "'");
  auto wanted = [&](const std::string& s) { return std::find(steps.begin(), steps.end(), s) != steps.end(); };
  const auto start = std::chrono::steady_clock::now();
  int step = 0;
  const int step_count = static_cast<int>(std::count_if(kParts.begin(), kParts.end(), wanted));
  auto say = [&](const std::string& what) {
    std::fprintf(stderr, "[reproduce %6.1f s] %s\n",
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), what.c_str());
  };
  auto label = [&](const std::string& part) { return "reproduce " + std::to_string(step) + "/" + std::to_string(step_count) + " " + part; };
  const PaperClaims paper = LoadPaperClaims();
  const fs::path root(o.out);
  fs::create_directories(root);
  const fs::path params = root / "identify" / "params";
  Part identify = Earlier(root, "identify/metrics.json"), coulomb = Earlier(root, "identify/coulomb/metrics.json");
  if (wanted("identify")) {
    ++step;
    const bool have = fs::exists(params / "leader_coulomb.yaml") && fs::exists(params / "follower_coulomb.yaml") &&
                      fs::exists(params / "leader.yaml") && fs::exists(params / "follower.yaml");
    if (have && !o.reidentify) {
      say("identification: reusing " + params.string() + " (--reidentify to run it again)");
    } else {
      fs::create_directories(params);
      say("identification of both arms with viscous friction (the paper's model, Table I), and with viscous and "
          "Coulomb friction (the controllers keep its viscous part)");
      const std::vector<json> m = Identify({"viscous", "viscous,coulomb"}, params,
                                           {root / "identify", root / "identify" / "coulomb"}, label("identify"), o.workers);
      identify.metrics = m[0];
      coulomb.metrics = m[1];
      identify.this_run = coulomb.this_run = true;
    }
  }
  const bool own = fs::exists(params / "leader_coulomb.yaml") && fs::exists(params / "follower_coulomb.yaml");
  const std::string parameters_dir = own ? params.string() : "";
  if (!own) say("controllers use the shipped parameters in models/ident (no identification in " + o.out + ")");

  Part evaluate = Earlier(root, "evaluate/metrics.json");
  if (wanted("evaluate")) {
    ++step;
    say("transparency evaluation: free motion and hard contact, the group's protocols and the project's, each with "
        "the paper's-text and the group's implementation, six controllers");
    std::vector<ExperimentConfig> experiments;
    for (const std::string& f : kEvaluationFiles)
      for (const Implementation impl : {Implementation::kPaper, Implementation::kGroup}) {
        ExperimentConfig e = LoadExperiment(ModelPath(f));
        e.bilateral.parameters_dir = parameters_dir;
        if (impl == Implementation::kGroup) {
          SetImplementation(&e, impl);
          e.name += kGroupImplementationSuffix;
        } else if (ImplementationOf(e) != Implementation::kPaper) {
          continue;  // a file that already runs the group's implementation is run once
        }
        e.Validate();
        experiments.push_back(e);
      }
    const std::string dir = (root / "evaluate").string();
    EvaluationResult r;
    {
      Progress progress(label("evaluate"));
      r = RunEvaluation(experiments, dir, progress.Steps(), Parallel{o.workers, {}});
    }
    const std::string note = WriteEvaluationReport(dir, r);
    if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
    evaluate.metrics = EvaluationMetrics(r);
    evaluate.this_run = true;
  }

  Part door = Earlier(root, "door/metrics.json");
  if (wanted("door")) {
    ++step;
    say(std::string("door opening, six controllers") + (o.render ? ", with renders" : ", renders off"));
    DoorStudyConfig c = LoadDoorStudy(ModelPath(kDoorFile));
    c.settings.bilateral.parameters_dir = parameters_dir;
    c.Validate();
    const std::string dir = (root / "door").string();
    DoorStudyResult r;
    {
      Progress progress(label("door"));
      r = RunDoorStudy(c, dir, o.render, [&](double f, const std::string& l) { progress.Update(f, l); },
                       Parallel{o.workers, {}});
    }
    if (!r.render_note.empty()) std::fprintf(stderr, "note: %s\n", r.render_note.c_str());
    const std::string note = WriteDoorReport(dir, c, r);
    if (!note.empty()) std::fprintf(stderr, "note: %s\n", note.c_str());
    door.metrics = DoorStudyMetrics(c, r);
    door.this_run = true;
  }

  Part sweep = Earlier(root, "sweep/metrics.json");
  if (wanted("sweep")) {
    ++step;
    // The stability limits of the paper (Cf = 1 unstable, Cf = 0.5 passive; alpha = 1 unstable,
    // 0.25 stable), on 4c-DC in hard contact; the values the claims name are always included.
    const ExperimentConfig e = [&] {
      ExperimentConfig x = LoadExperiment(ModelPath(kSweepFile));
      x.bilateral.parameters_dir = parameters_dir;
      return x;
    }();
    std::map<std::string, std::set<double>> values{{"cf", {0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}},
                                                   {"alpha", {0.25, 0.5, 0.75, 1.0}}};
    for (const auto& claim : paper.claims)
      for (const auto& [key, v] : claim.setting)
        if (v.is_number() && (key == "force_gain" || key == "acceleration_scale"))
          values[key == "force_gain" ? "cf" : "alpha"].insert(v.get<double>());
    for (const auto& [parameter, set] : values) {
      say("sweep of " + parameter + " on hard contact, 4c-DC");
      Progress progress(label("sweep " + parameter));
      const auto points = RunSweep(e, "4c-DC", parameter, std::vector<double>(set.begin(), set.end()), 0,
                                   progress.Count(parameter), Parallel{o.workers, {}});
      progress.Finish();
      WriteSweepReport((root / "sweep").string(), e, "4c-DC", parameter, points, 0);
    }
    sweep.metrics = ReadJson(root / "sweep" / "metrics.json");
    sweep.this_run = true;
  }

  // The claims, from every part's metrics.
  ResultsData data;
  data.out = o.out;
  data.identify = identify.metrics;
  data.identify_coulomb = coulomb.metrics;
  data.evaluate = evaluate.metrics;
  data.door = door.metrics;
  data.sweep = sweep.metrics;
  const json claims = ClaimsJson(CheckClaims(paper, data));

  std::ostringstream md;
  md << "# s4c: the paper, reproduced in the sim\n\n"
     << "Noohian et al., *Sensorless Four-Channel Control Architecture Using Inverse Dynamics Modeling for "
        "Human-Scale Bilateral Teleoperation*, rerun on the simulated WAMs by `s4c reproduce`, composed from the "
        "parts' `metrics.json`. Full reports:";
  for (const auto& [name, part, file] : {std::make_tuple("identification", &identify, "identify/report.md"),
                                         std::make_tuple("transparency evaluation", &evaluate, "evaluate/report.md"),
                                         std::make_tuple("door", &door, "door/report.md")})
    if (!part->metrics.is_null()) md << " [" << name << "](" << file << ")";
  md << ". Controllers' parameters: " << (own ? "identified in `identify/params/`" : "the shipped `models/ident/`")
     << ".\n\n";

  md << "## The paper's claims\n\n"
     << "Every claim of the paper (`scenarios/paper_claims.yaml`), checked on every run that has its data. A claim "
        "agrees only when its direction holds at every joint named and, where the paper claims p < 0.05, the sim's "
        "Welch p < 0.05 too (and a claim that a controller is better needs that controller to run without a fault). "
        "Where the sim differs, `docs/teleoperation.md` gives the evidence and the mechanism.\n\n"
     << "### On the group's protocols, with the group's metric formulas\n\n"
        "The transparency claims are compared as the paper's numbers were made: on the paper's group's protocols "
        "(`scenarios/free_motion_group.yaml`, `scenarios/hard_contact_group.yaml`) and with their formulas (whole "
        "log; the `group_` metrics). Each claim is shown with the controllers as the paper's text describes them and "
        "as the group's code implements them (`controller: {implementation: group}`), at Cf = 0.5.\n\n"
     << ClaimsSideBySideMarkdown(claims, "group") << "\n"
     << "### The other claims and runs\n\n" << ClaimsMarkdown(claims, {}, true, "group") << "\n";

  if (!identify.metrics.is_null()) {
    md << "## Identification (Table I)" << Provenance(identify) << "\n\n"
       << "Validation NRMSE per joint, mean (std) % over " << identify.metrics.value("validation_trajectories", 0)
       << " trajectories, the paper's model (viscous friction); the paper's values after each arm's column.\n\n";
    const std::string estimate = identify.metrics.value("has_feasible", false) ? "feasible" : "ols";
    md << (estimate == "feasible" ? "Physically feasible estimate (as the paper):\n\n" : "OLS estimate:\n\n")
       << TableOneMarkdown(paper, identify.metrics, estimate)
       << "\nWhere the sim differs: `docs/identification.md` (J1's dry friction, which a viscous-only model cannot "
          "fit; the Coulomb-aware fit brings it down).\n\n";
  }
  if (!evaluate.metrics.is_null()) {
    const json& ex = evaluate.metrics["experiments"];
    std::string hard_contact;
    std::vector<std::string> order;
    for (const auto& n : evaluate.metrics.value("order", json::array())) order.push_back(n.get<std::string>());
    for (const auto& n : order)
      if (ex[n]["settings"].value("kind", "") == "hard_contact" && hard_contact.empty()) hard_contact = n;
    // Stability first: which controllers the supervisor stopped, per protocol and implementation.
    md << "## Stability at the paper's Cf" << Provenance(evaluate) << "\n\nTrials with a supervisor fault, of all "
          "trials, per controller and experiment (`" << kGroupImplementationSuffix
       << "`: the group's implementation).\n\n| controller |";
    for (const auto& n : order) md << " " << n << " (Cf " << Num(JsonDouble(ex[n]["settings"], "force_gain")) << ") |";
    md << "\n|---|";
    for (size_t i = 0; i < order.size(); ++i) md << "---|";
    md << "\n";
    std::vector<std::string> controllers;
    for (const auto& n : order)
      for (const auto& c : ex[n]["settings"].value("controllers", json::array()))
        if (std::find(controllers.begin(), controllers.end(), c.get<std::string>()) == controllers.end())
          controllers.push_back(c.get<std::string>());
    for (const auto& c : controllers) {
      md << "| " << c << " |";
      for (const auto& n : order) {
        int trials = 0, faulted = 0;
        for (const auto& t : ex[n].value("trials", json::array()))
          if (t.value("controller", "") == c) ++trials, faulted += t.value("faults", 0) > 0;
        md << " " << (trials ? std::to_string(faulted) + " of " + std::to_string(trials) : "—") << " |";
      }
      md << "\n";
    }
    md << "\n";
    // Table III as the paper made it: the group's protocol and formula, both implementations.
    std::vector<std::string> table3;
    for (const auto& n : order)
      if (ex[n]["settings"].value("kind", "") == "hard_contact" && ex[n]["settings"].value("protocol", "") == "group")
        table3.push_back(n);
    if (table3.empty() && !hard_contact.empty()) table3.push_back(hard_contact);
    for (const auto& n : table3) {
      const bool group = ex[n]["settings"].value("protocol", "") == "group";
      md << "## External-torque estimation (Table III): `" << n << "`" << Provenance(evaluate) << "\n\n"
         << "Weights on the leader, the follower on the scale, as the paper"
         << (group ? "; the group's formula (estimates through a 5 Hz RC low-pass, error over the mean of the estimate, "
                     "whole log)"
                   : "")
         << "; implementation " << ex[n]["settings"].value("implementation", "paper") << ".\n\n"
         << TableThreeMarkdown(paper, ex[n], group ? "group" : "project") << "\n";
    }
    md << "## Transparency" << Provenance(evaluate) << "\n\nBar charts of every experiment (mean and std over the "
          "trials, one panel per joint with its own scale; J2 and J4 are the headline joints):\n\n";
    for (const auto& n : order)
      for (const auto& key : ex[n].value("metrics", json::array())) {
        const std::string png = "evaluate/" + n + "_" + key.get<std::string>() + ".png";
        if (key.get<std::string>().find("estimation") == std::string::npos && fs::exists(root / png))
          md << "![" << n << " " << key.get<std::string>() << "](" << png << ")\n";
      }
    md << "\n";
  }
  if (!sweep.metrics.is_null()) {
    md << "## Stability: sweeps" << Provenance(sweep) << "\n\n";
    for (const auto& [parameter, s] : sweep.metrics["sweeps"].items()) {
      std::string text = SweepReport(s, fs::exists(root / "sweep" / ("sweep_" + parameter + ".png")));
      // The sweep's own headings and links, one level down and from the top folder.
      text.replace(0, 2, "###");
      const auto link = text.find("](sweep_");
      if (link != std::string::npos) text.insert(link + 2, "sweep/");
      md << text << "\n";
    }
  }
  if (!door.metrics.is_null()) {
    md << "## Door opening" << Provenance(door) << "\n\n" << DoorOutcomeMarkdown(door.metrics);
    if (fs::exists(root / "door" / "door_4c-DC.png")) md << "![door 4c-DC](door/door_4c-DC.png)\n\n";
    if (!door.this_run) {
      md << "Key frames: see `door/report.md` of that run.\n\n";
    } else if (!door.metrics.value("render", false)) {
      md << "Renders were off for this run (`--no-render`): no key frames.\n\n";
    } else {
      // 4c-DC's key frames, event by event, from every camera this run rendered them with.
      for (const std::string event : {"approach", "handle", "contact", "open"})
        for (const auto& k : door.metrics["key_frames"])
          if (k.value("controller", "") == "4c-DC" && k.value("event", "").rfind(event, 0) == 0)
            md << "![" << k.value("event", "") << "](door/" << k.value("file", "") << ") ";
      md << "\n\n";
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  md << "Wall time of this run: " << Num(wall) << " s.\n";

  json top;
  top["wall_seconds"] = wall;
  top["claims"] = claims;
  for (const auto& [name, part] : {std::make_pair("identify", &identify), std::make_pair("identify_coulomb", &coulomb),
                                   std::make_pair("evaluate", &evaluate), std::make_pair("door", &door),
                                   std::make_pair("sweep", &sweep)})
    top["parts"][name] = {{"file", part->file}, {"present", !part->metrics.is_null()}, {"this_run", part->this_run}};
  WriteFileAtomically((root / "metrics.json").string(), top.dump(1) + "\n");
  // The report last: a run that dies before it leaves no report that looks complete.
  WriteFileAtomically((root / "report.md").string(), md.str());
  const json& n = claims["counts"];
  say("claims: " + std::to_string(n.value("agrees", 0)) + " agree, " + std::to_string(n.value("disagrees", 0)) +
      " disagree, " + std::to_string(n.value("undecided", 0)) + " undecided, " + std::to_string(n.value("not run", 0)) +
      " not run");
  say("wrote " + (root / "report.md").string());
  return 0;
}

}  // namespace s4c::scenarios
