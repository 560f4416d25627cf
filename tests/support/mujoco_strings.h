#pragma once
// Loads a MuJoCo model from MJCF held in memory: `files` maps file names (as used by
// <include file="..."/>) to their text; `main` is the one to load. Returns null and fills
// `error` on failure. The caller owns the model (mj_deleteModel).

#include <mujoco/mujoco.h>

#include <cstring>
#include <map>
#include <string>

namespace s4c::testing {

inline mjModel* LoadMjcfStrings(const std::map<std::string, std::string>& files, const std::string& main,
                                std::string* error) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  for (const auto& [name, text] : files) {
    mj_makeEmptyFileVFS(&vfs, name.c_str(), static_cast<int>(text.size()));
    std::memcpy(vfs.filedata[mj_findFileVFS(&vfs, name.c_str())], text.data(), text.size());
  }
  char buf[1000] = "";
  mjModel* m = mj_loadXML(main.c_str(), &vfs, buf, sizeof(buf));
  mj_deleteVFS(&vfs);
  if (error) *error = buf;
  return m;
}

}  // namespace s4c::testing
