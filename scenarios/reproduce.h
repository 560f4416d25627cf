#pragma once
// `s4c reproduce`: the main job. Identifies both arms (the paper's viscous model, and the
// viscous + Coulomb model whose viscous part the controllers use), runs the transparency
// evaluation and the door study (and, when asked, the Cf and alpha sweeps), and composes one
// report from their metrics: every claim of the paper checked (or marked not run), Tables I and
// III marked against the paper's, the key frames this run rendered.

#include <string>
#include <vector>

namespace s4c::scenarios {

/// The scenario files of the paper's experiments, as the main job and the commands run them by
/// default, all at the paper's Cf = 0.5: free motion and hard contact as the paper's group ran
/// them (the paper's claims are compared on these), then the project's own protocols; the door
/// study; the sweeps' scenario.
inline const std::vector<std::string> kEvaluationFiles{"scenarios/free_motion_group.yaml",
                                                       "scenarios/hard_contact_group.yaml",
                                                       "scenarios/free_motion.yaml",
                                                       "scenarios/hard_contact.yaml"};
/// `s4c reproduce` runs each evaluation file twice: as the file says (the paper's text unless it
/// names another implementation) and with the paper's group's implementation, whose experiment
/// names end in kGroupImplementationSuffix.
inline const std::string kGroupImplementationSuffix = ".group_impl";
inline const std::string kDoorFile = "scenarios/door.yaml";
inline const std::string kSweepFile = "scenarios/hard_contact.yaml";

struct ReproduceOptions {
  std::string out = "results";                 ///< results folder
  std::string only = "identify,evaluate,door"; ///< parts to run: identify, evaluate, door, sweep
  bool reidentify = false;                     ///< identify even if <out>/identify/params holds parameters
  bool render = true;                          ///< door key frames and videos
  int workers = 1;                             ///< threads of each part's jobs (-j), >= 1
};

/// Runs the parts asked for and writes <out>/report.md and <out>/metrics.json (the claims'
/// verdicts and which part's data came from this run). Parts not run this time are composed from
/// the metrics.json an earlier run left in <out>, and say so. Progress on stderr. Throws
/// ConfigError on an unknown part. Returns the exit code.
int Reproduce(const ReproduceOptions& options);

}  // namespace s4c::scenarios
