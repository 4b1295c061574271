// Per-room-type class vocabularies and the 3D-FUTURE category -> class tables
// (ATISS, docs/formats.md §3). One JSON file a room type in `configsDir()/classes/`:
//   {"room_type": "bedroom", "classes": [ordered vocabulary],
//    "categories": {"<lower-cased 3D-FUTURE category>": "<class>", ...}}
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace voxscene {

// The project's configs folder: $VOXSCENE_CONFIGS if set (and not empty), else
// dataDir()/configs (util/data_dir.h: the installed share/voxscene or the source tree).
std::filesystem::path configsDir();

// Every room type the readers and commands know (docs/formats.md §4), in this order:
// bedroom, livingroom, diningroom, library, shelf.
const std::vector<std::string>& roomTypes();
bool isRoomType(const std::string& room_type);
// "bedroom, livingroom, diningroom, library, shelf", for messages.
std::string roomTypeList();

// The form a 3D-FUTURE category is looked up in: trimmed, lower-cased, " / " -> "/"
// ("Lounge Chair / Cafe Chair / Office Chair" -> "lounge chair/cafe chair/office chair").
std::string normaliseCategory(const std::string& category);

// Lower case, runs of anything but ASCII letters and digits -> one '_', no '_' at the
// ends: "Double Bed" -> "double_bed", "floor-lamp" -> "floor_lamp".
std::string snakeCase(const std::string& s);

// Ceiling and pendant lamps (any class naming a lamp and "ceiling" or "pendant"): they
// hang from the ceiling, so what is under them is no support and the floor not theirs.
bool hangsFromCeiling(const std::string& cls);

// Room-type selection by substring of the lower-cased dataset type (docs/formats.md §2):
// bedroom <- "bed", livingroom <- "living", diningroom <- "dining", library <- "library",
// shelf <- "shelf". "LivingDiningRoom" matches both livingroom and diningroom. Any other
// `room_type` matches nothing.
bool roomTypeMatches(const std::string& dataset_type, const std::string& room_type);

// Thread-safety: immutable once loaded; const methods may be called from several threads.
class ClassTable {
 public:
  // Reads `configsDir()/classes/<room_type>.json`. Throws ConfigError naming the room
  // type and the folder when no such file exists, and as `fromFile` otherwise.
  static ClassTable load(const std::string& room_type);
  // Throws IoError when unreadable, FormatError on JSON syntax errors, ConfigError naming
  // the file and key for unknown keys, wrong types, duplicate classes, or a category
  // mapped to a class that is not in the vocabulary.
  static ClassTable fromFile(const std::filesystem::path& path);

  const std::string& roomType() const { return room_type_; }
  // The ordered vocabulary; a class's index is its position here.
  const std::vector<std::string>& classes() const { return classes_; }
  // Class of a 3D-FUTURE category (normalised first); nullopt when this room type has none.
  std::optional<std::string> classOf(const std::string& future_category) const;
  // Index of a class name in `classes()`, or -1.
  int indexOf(const std::string& cls) const;

  // The class a planner's category name stands for: a class itself, its snake_case form
  // (lower case, runs of other characters -> '_': "Double Bed" -> "double_bed"), or a
  // 3D-FUTURE category of the table (as written or in snake_case); nullopt otherwise.
  std::optional<std::string> matchClass(const std::string& name) const;
  // The class whose name or category is most like `name` (snake_case, plural 's'
  // dropped from words): token overlap (Jaccard) + 1 - normalised edit distance, in
  // [0, 2]; the first of the vocabulary, then the categories, wins a tie.
  struct NearestClass {
    std::string cls;
    double similarity = -1.0;
  };
  NearestClass nearestClass(const std::string& name) const;
  // Below this similarity (no shared word and under half the letters alike) a name is
  // no near miss of any class: "spaceship" is an error, not a chair.
  static constexpr double kMinSimilarity = 0.5;

 private:
  std::string room_type_;
  std::vector<std::string> classes_;
  std::unordered_map<std::string, int> class_index_;
  std::unordered_map<std::string, std::string> categories_;  // normalised category -> class
  // (snake_case name, class) for matching: the classes, then the categories in file order.
  std::vector<std::pair<std::string, std::string>> match_names_;
};

}  // namespace voxscene
