// What a joint's name is evidence of (humanoid_detect.h analyse_name).
#include <algorithm>
#include <cctype>
#include <string>
#include <vector>

#include "humanoid_detect.h"

namespace strider::motion::humanoid_detail {

namespace {

bool has(const std::string& s, const char* word) { return s.find(word) != std::string::npos; }

std::vector<std::string> name_tokens(std::string_view name) {
  if (const auto colon = name.rfind(':'); colon != std::string_view::npos)
    name = name.substr(colon + 1);  // namespaces: mixamorig:Hips
  std::vector<std::string> out;
  std::string cur;
  auto flush = [&] {
    if (!cur.empty()) out.push_back(cur);
    cur.clear();
  };
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(c)) {
      flush();
      continue;
    }
    if (!cur.empty()) {
      const unsigned char p = static_cast<unsigned char>(cur.back());
      const bool next_lower =
          i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
      if ((std::islower(p) && std::isupper(c)) || (!!std::isdigit(p) != !!std::isdigit(c)) ||
          (std::isupper(p) && std::isupper(c) && next_lower))
        flush();
    }
    cur += static_cast<char>(std::tolower(c));
  }
  flush();
  // Rig prefixes: Bip01, Bip001, Character1, ...
  static const char* prefixes[] = {"bip",      "biped",    "character", "char", "mixamorig",
                                   "armature", "skeleton", "rig",       "def"};
  if (out.size() >= 2)
    for (const char* p : prefixes)
      if (out[0] == p) {
        const bool numbered =
            out.size() >= 3 && std::isdigit(static_cast<unsigned char>(out[1][0]));
        out.erase(out.begin(), out.begin() + (numbered ? 2 : 1));
        break;
      }
  return out;
}

}  // namespace

NameInfo analyse_name(std::string_view name) {
  NameInfo info;
  auto tokens = name_tokens(name);
  static const char* body_words[] = {"hand",     "foot",   "thigh", "shin",     "shldr", "collar",
                                     "forearm",  "toe",    "hip",   "arm",      "leg",   "knee",
                                     "elbow",    "wrist",  "ankle", "shoulder", "up",    "low",
                                     "clavicle", "finger", "thumb", "index",    "ball",  "calf"};
  std::string core;
  std::vector<std::string> kept;
  for (auto& t : tokens) {
    if (t == "left" || t == "l" || t == "lf" || t == "lft") {
      info.side = 1;
      continue;
    }
    if (t == "right" || t == "r" || t == "rt" || t == "rgt") {
      info.side = -1;
      continue;
    }
    for (const char* w : {"left", "right"})
      if (t.size() > std::string(w).size() && t.rfind(w, 0) == 0) {
        info.side = w[0] == 'l' ? 1 : -1;
        t = t.substr(std::string(w).size());
      }
    if (t.size() > 3 && (t[0] == 'l' || t[0] == 'r'))  // lhand, rfoot, lshldr
      for (const char* w : body_words)
        if (t.compare(1, std::string(w).size(), w) == 0) {
          info.side = t[0] == 'l' ? 1 : -1;
          t = t.substr(1);
          break;
        }
    if (std::isdigit(static_cast<unsigned char>(t[0]))) continue;
    kept.push_back(t);
    core += t;
  }
  static const char* ignored_words[] = {
      "twist",   "roll", "finger", "thumb",  "index", "middle", "ring", "pinky",  "little",
      "rigmesh", "mesh", "prop",   "helper", "dummy", "eye",    "jaw",  "tongue", "teeth",
      "brow",    "nose", "cheek",  "weapon", "share", "nub",    "bone"};
  for (const char* w : ignored_words)
    if (has(core, w)) info.ignored = true;
  static const char* ignored_tokens[] = {"end",    "site", "tip",  "top", "ik",  "pole",
                                         "target", "ctrl", "null", "lip", "lid", "ear"};
  for (const auto& t : kept)
    for (const char* w : ignored_tokens)
      if (t == w) info.ignored = true;
  auto& e = info.evidence;
  auto set = [&](Part p, double v) { e[p] = std::min(e[p], v); };
  // Legs.
  const bool upper_leg =
      has(core, "thigh") || has(core, "upleg") || has(core, "upperleg") || has(core, "femur");
  if (upper_leg) set(kUpperLeg, -2);
  if (has(core, "pelvis")) set(kHips, -2);
  if (has(core, "hip")) {
    if (info.side != 0)
      set(kUpperLeg, -1.5);
    else
      set(kHips, -2);
  }
  if (has(core, "knee") || has(core, "shin") || has(core, "calf") || has(core, "lowerleg") ||
      has(core, "tibia") || has(core, "loleg"))
    set(kLowerLeg, -2);
  else if (has(core, "leg") && !upper_leg)
    set(kLowerLeg, -1.5);
  const bool toe = has(core, "toe") || has(core, "ball");
  if (toe) set(kToes, -2);
  if (has(core, "ankle") || (has(core, "foot") && !toe)) set(kFoot, -2);
  // Arms.
  if (has(core, "clavicle") || has(core, "collar") || has(core, "clav")) set(kShoulder, -2);
  const bool upper_arm = has(core, "upperarm") || has(core, "uparm") || has(core, "shldr") ||
                         has(core, "bicep") || has(core, "humerus");
  const bool fore_arm = has(core, "forearm") || has(core, "lowerarm") || has(core, "elbow") ||
                        has(core, "loarm") || has(core, "ulna");
  if (upper_arm) set(kUpperArm, -2);
  if (fore_arm) set(kLowerArm, -2);
  if (has(core, "shoulder")) {
    set(kShoulder, -1);
    set(kUpperArm, -1);
  }
  if (has(core, "arm") && !upper_arm && !fore_arm) set(kUpperArm, -1.5);
  if (has(core, "hand") || has(core, "wrist")) set(kHand, -2);
  // Torso and head.
  if (has(core, "spine") || has(core, "abdom") || has(core, "torso") || has(core, "back") ||
      has(core, "waist"))
    set(kSpine, -1);
  if (has(core, "chest") || has(core, "thorax")) set(kChest, -2);
  if (has(core, "neck")) set(kNeck, -2);
  if (has(core, "head") || has(core, "skull")) set(kHead, -2);
  return info;
}

}  // namespace strider::motion::humanoid_detail
