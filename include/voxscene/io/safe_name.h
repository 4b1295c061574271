// Identifiers that become file or folder names (scene ids, model ids, category names in
// file names) come from files a user did not write: a scene_id of "../victim" must not
// make `generate` write outside --out. Every such identifier passes this check where it
// is read, so no write, rename or delete can leave the folder the user named.
#pragma once

#include <cstddef>
#include <string>

namespace voxscene {

// The longest safe name: a file name's 255 bytes less what the names made of it add (a
// temporary's 11 bytes, a suffix such as "_glb.js" or ".json"), so that a name that passes
// where it is read never fails after the work.
inline constexpr std::size_t kMaxSafeNameBytes = 200;

// True when `name` is one ordinary path component: not empty, at most kMaxSafeNameBytes,
// not starting with '.' (the temporaries' names, and "." and ".."), no '/' or '\\' or
// control characters (bytes < 0x20 and 0x7f).
bool isSafeName(const std::string& name);

// Throws FormatError "<where>: '<name>' cannot be used as a file name (...)" unless
// isSafeName(name). `where` names the file and the field, e.g. "a.json: scenes[3].scene_id".
void requireSafeName(const std::string& name, const std::string& where);

}  // namespace voxscene
