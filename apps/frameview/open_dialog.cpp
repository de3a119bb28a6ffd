#include "open_dialog.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <system_error>

#include "framefield/core/error.h"

namespace framefield::view {
namespace fs = std::filesystem;
namespace {

std::string lower_extension(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace

bool OpenDialog::is_image_name(const std::string& name) {
  static const char* const kImages[] = {".png", ".jpg",  ".jpeg", ".tif", ".tiff", ".exr", ".ppm",
                                        ".pgm", ".pnm",  ".webp", ".bmp", ".hdr",  ".tga"};
  const std::string ext = lower_extension(name);
  return std::any_of(std::begin(kImages), std::end(kImages), [&](const char* e) { return ext == e; });
}

bool OpenDialog::is_json_name(const std::string& name) { return lower_extension(name) == ".json"; }

void OpenDialog::show(const std::string& directory) {
  shown_ = true;
  std::error_code ec;
  const std::string start = directory.empty() ? fs::current_path(ec).string() : directory;
  if (!list(start) && directory_.empty()) list(fs::current_path(ec).string());
}

void OpenDialog::set_filter(Filter filter) {
  filter_ = filter;
  if (!directory_.empty()) list(directory_);
}

bool OpenDialog::enter(const std::string& directory) {
  const fs::path p(directory);
  return list(p.is_absolute() ? p.string() : (fs::path(directory_) / p).string());
}

bool OpenDialog::list(const std::string& directory) {
  std::error_code ec;
  fs::path dir = fs::weakly_canonical(fs::absolute(directory, ec), ec);
  if (ec || !fs::is_directory(dir, ec)) {
    error_ = "'" + directory + "' is not a directory that can be read";
    return false;
  }
  std::vector<Entry> dirs, files;
  fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  if (ec) {
    error_ = "cannot list '" + dir.string() + "': " + ec.message();
    return false;
  }
  for (const fs::directory_entry& e : it) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // hidden files
    std::error_code kind;
    if (e.is_directory(kind)) {
      dirs.push_back({name, true});
      continue;
    }
    const bool image = is_image_name(name), json = is_json_name(name);
    const bool keep = filter_ == Filter::all || (filter_ == Filter::images && image) ||
                      (filter_ == Filter::json && json) || (filter_ == Filter::openable && (image || json));
    if (keep) files.push_back({name, false});
  }
  const auto by_name = [](const Entry& a, const Entry& b) { return a.name < b.name; };
  std::sort(dirs.begin(), dirs.end(), by_name);
  std::sort(files.begin(), files.end(), by_name);
  entries_.clear();
  if (dir.has_parent_path() && dir != dir.root_path()) entries_.push_back({"..", true});
  entries_.insert(entries_.end(), dirs.begin(), dirs.end());
  entries_.insert(entries_.end(), files.begin(), files.end());
  directory_ = dir.string();
  typed_ = directory_;
  error_.clear();
  selected_ = -1;
  listing_changed_ = true;
  return true;
}

std::string OpenDialog::pick(const std::string& name) {
  const auto it = std::find_if(entries_.begin(), entries_.end(), [&](const Entry& e) { return e.name == name; });
  if (it == entries_.end())
    throw InvalidInput("the Open dialog lists no '" + name + "' in '" + directory_ + "'");
  if (!it->directory) return (fs::path(directory_) / name).string();
  const std::string target = name == ".." ? fs::path(directory_).parent_path().string()
                                          : (fs::path(directory_) / name).string();
  if (!list(target)) throw InvalidInput(error_);
  return {};
}

bool OpenDialog::take_rows_changed() {
  const bool changed = rows_changed_;
  rows_changed_ = false;
  return changed;
}

bool OpenDialog::take_listing_changed() {
  const bool changed = listing_changed_;
  listing_changed_ = false;
  return changed;
}

std::string OpenDialog::draw(float width, float height) {
  if (!shown_) return {};
  std::string chosen;
  const float w = std::min(560.0f, width - 40.0f), h = std::min(520.0f, height - 40.0f);
  ImGui::SetNextWindowPos(ImVec2(0.5f * width, 0.5f * height), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(w, h), ImGuiCond_Always);
  bool open = true;
  ImGui::Begin("Open an image or a constraints file", &open,
               ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoMove);
  if (ImGui::Button("Up")) enter(fs::path(directory_).parent_path().string());
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-1.0f);
  if (ImGui::InputText("##directory", &typed_, ImGuiInputTextFlags_EnterReturnsTrue)) enter(typed_);
  int filter = static_cast<int>(filter_);
  ImGui::SetNextItemWidth(260.0f);
  if (ImGui::Combo("show", &filter, "images and .json\0images\0.json\0all files\0"))
    set_filter(static_cast<Filter>(filter));
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.35f, 0.3f, 1.0f));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::BeginChild("entries", ImVec2(0.0f, -ImGui::GetFrameHeightWithSpacing()), true);
  std::string enter_dir;
  std::vector<std::pair<float, float>> rows;
  for (int i = 0; i < static_cast<int>(entries_.size()); ++i) {
    const Entry& e = entries_[i];
    const std::string label = e.directory ? e.name + "/" : e.name;
    const bool clicked =
        ImGui::Selectable(label.c_str(), i == selected_, ImGuiSelectableFlags_AllowDoubleClick);
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    rows.emplace_back(0.5f * (lo.x + hi.x), 0.5f * (lo.y + hi.y));
    if (clicked) {
      selected_ = i;
      if (e.directory)
        enter_dir = e.name;
      else if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left))
        chosen = (fs::path(directory_) / e.name).string();
    }
  }
  ImGui::EndChild();
  if (rows != rows_) {
    rows_ = std::move(rows);
    rows_changed_ = true;
  }
  const bool can_open = selected_ >= 0 && selected_ < static_cast<int>(entries_.size()) &&
                        !entries_[selected_].directory;
  if (ImGui::Button("Open") && can_open) chosen = (fs::path(directory_) / entries_[selected_].name).string();
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) open = false;
  ImGui::End();
  if (!enter_dir.empty()) {
    try {
      pick(enter_dir);
    } catch (const InvalidInput&) {
      // error() says why; the old listing stays
    }
  }
  if (!open) shown_ = false;
  return chosen;
}

}  // namespace framefield::view
