#pragma once
/// \file open_dialog.h
/// frameview's Open dialog: an ImGui window listing one directory (".." first, then
/// its directories, then the files the filter lets through, each group sorted by name)
/// to open an image or a constraints file. A click on a directory enters it, a double
/// click on a file (or a click and the Open button) chooses it. It lists files and
/// knows nothing of what they hold; every error (an unreadable directory, a name that is
/// not listed) is a message, never an exception out of draw().

#include <string>
#include <utility>
#include <vector>

namespace framefield::view {

class OpenDialog {
 public:
  enum class Filter { openable, images, json, all };
  struct Entry {
    std::string name;  ///< file name ("..": the parent)
    bool directory = false;
  };

  /// Shows the dialog listing `directory` (the current directory if empty).
  void show(const std::string& directory);
  void hide() { shown_ = false; }
  bool shown() const { return shown_; }

  /// The directory listed (absolute, normalised) and its entries.
  const std::string& directory() const { return directory_; }
  const std::vector<Entry>& entries() const { return entries_; }
  /// Why the directory could not be listed (empty if it could).
  const std::string& error() const { return error_; }
  void set_filter(Filter filter);

  /// Enters `directory` (relative to the listed one, or absolute) and lists it.
  /// False (error() says why) if it cannot be listed; the old listing then stays.
  bool enter(const std::string& directory);

  /// Acts on the listed entry `name` as a double click does: a directory (or "..") is
  /// entered and "" returned; a file's path is returned. \throw InvalidInput naming
  /// the entry and the directory if no such entry is listed (or it cannot be entered).
  std::string pick(const std::string& name);

  /// True once per listing: the listing changed since the last call.
  bool take_listing_changed();

  /// Draws the window in a `width` x `height` window (pixels); returns the path of the
  /// file the person chose this frame, or "".
  std::string draw(float width, float height);

  /// Where the last draw() put each entry's row: its centre in window pixels, in the
  /// order of entries() (empty before the first draw of a listing).
  const std::vector<std::pair<float, float>>& row_centres() const { return rows_; }
  /// True once per change of row_centres() (a new listing drawn, a scroll).
  bool take_rows_changed();

  /// True for the names the filter `images` lets through (by extension, any case).
  static bool is_image_name(const std::string& name);
  static bool is_json_name(const std::string& name);

 private:
  bool list(const std::string& directory);

  bool shown_ = false;
  Filter filter_ = Filter::openable;
  std::string directory_, error_, typed_;
  std::vector<Entry> entries_;
  int selected_ = -1;
  bool listing_changed_ = false;
  std::vector<std::pair<float, float>> rows_;
  bool rows_changed_ = false;
};

}  // namespace framefield::view
