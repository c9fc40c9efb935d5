#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "report/run_data.h"

namespace accattack {

// Figures drawn by gnuplot (Debian package gnuplot-nox or gnuplot), each as PNG and SVG.
// Every figure leaves its gnuplot script and data next to the pictures, so it can be edited
// and re-rendered with `gnuplot NAME.gp`.
struct FigureOptions {
  int width_px = 1600;   // PNG/SVG width
  int height_px = 1000;  // single figures; panels are taller
  std::string font = "Sans,16";
};

// Throws InvalidInput("... install gnuplot ...") when no gnuplot is on PATH.
std::string FindGnuplot();

// Renders a gnuplot body (everything after the terminal and output) into BASE.png and
// BASE.svg, leaving BASE.gp next to them; returns BASE.
std::filesystem::path RenderGnuplot(const std::filesystem::path& base, const std::string& body,
                                    const FigureOptions& opt = {});

// The paper's speed-profile figure: speed of every vehicle over time, attack span shaded grey.
// Returns the base path (without extension) of the written NAME.png / NAME.svg.
std::filesystem::path PlotSpeed(const RunData& run, const std::filesystem::path& out_dir,
                                const FigureOptions& opt = {});
// The displacement-profile (time-space) figure, collisions marked.
std::filesystem::path PlotDisplacement(const RunData& run, const std::filesystem::path& out_dir,
                                       const FigureOptions& opt = {});
// Panels (3 columns) of the same figures for several runs.
std::filesystem::path PlotSpeedPanel(const std::vector<RunData>& runs,
                                     const std::filesystem::path& out_dir,
                                     const FigureOptions& opt = {});
std::filesystem::path PlotDisplacementPanel(const std::vector<RunData>& runs,
                                            const std::filesystem::path& out_dir,
                                            const FigureOptions& opt = {});
// ASV bars (paper's ASV-comparison figure).
std::filesystem::path PlotAsvBars(const std::vector<RunData>& runs,
                                  const std::filesystem::path& out_dir,
                                  const FigureOptions& opt = {});
// Fuel bars: mean fuel of the ASV vehicles and fuel of the attacked ACC vehicle per run, with
// their percentage increase over the first run (the baseline) as lines (paper's fuel figure).
std::filesystem::path PlotFuelBars(const std::vector<RunData>& runs,
                                   const std::filesystem::path& out_dir,
                                   const FigureOptions& opt = {});

// The ACC vehicle the figures call "attacked": the first ACC vehicle with an attack, else the
// first ACC vehicle, else "".
std::string AttackedVehicle(const nlohmann::json& summary);

}  // namespace accattack
