#pragma once
/// \file script.h
/// frameview's event scripts (--script FILE): one command a line, '#' starts a comment.
/// Coordinates are image pixels of the source; the viewer replays each command through
/// the same code as the mouse and the keys, one command per drawn frame (a drag takes
/// several frames, `wait` as many as the solve needs).
///
///   open FILE              an image, or a constraints file (.json)
///   add-point X Y R        a point constraint (scale 1.5 x 1.5) at (X, Y) with radius R
///   add-pin X Y            a pin
///   add-polygon X0 Y0 X1 Y1 X2 Y2 ...   a polygon region (scale 1.5 x 1.5), >= 3 vertices
///   add-stroke W X0 Y0 X1 Y1 ...        a stroke of width W (scale 1.5 along, 1 across)
///   click X Y              a left click (with the current tool on empty ground: adds a
///                          point or pin, or a polygon or stroke vertex; grabs a handle)
///   double-click X Y       a left double click (ends a polygon or stroke being drawn)
///   drag X0 Y0 X1 Y1 [N]   press at (X0, Y0), move to (X1, Y1) in N frames (10), release;
///                          grabs any handle, a vertex of the selected polygon or stroke too
///   key NAME               a key binding: f, v, t, h, e, p, g, s, enter, escape,
///                          backspace, delete, ctrl+z, ctrl+shift+z, ctrl+d, ctrl+s,
///                          ctrl+e, ctrl+o, ctrl+q (see the panel)
///   pick NAME              in the Open dialog: enter the directory NAME (".." the
///                          parent) or open the file NAME, as a double click does
///   dialog-filter NAME     what the Open dialog lists: openable (images and .json),
///                          images, json or all
///   set-scale I SX SY      the scale of constraint I
///   view NAME              source, warped or both
///   save FILE              the constraints (JSON)
///   export FILE            the warp at full resolution, as framewarp writes it
///   screenshot FILE        the window (PNG)
///   wait                   until the live solve has caught up with every edit
///   sleep SECONDS          keep drawing and handling events
///   quit

#include <string>
#include <vector>

namespace framefield::view {

struct ScriptCommand {
  std::string name;             ///< the command word
  std::vector<double> numbers;  ///< its numbers
  std::string text;             ///< its file or key name
  int line = 0;                 ///< 1-based line in the script
};

/// Parses a script. \throw InvalidInput "<source>:<line>: <problem>" for an unknown
/// command, a missing or extra argument, or a number that is not finite.
std::vector<ScriptCommand> parse_script(const std::string& text, const std::string& source);

}  // namespace framefield::view
