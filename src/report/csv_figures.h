#pragma once
// Figures for the CSV files hydroservo writes: signals (simulate, experiment) and Bode data
// (analyze --bode, identify).

#include <optional>

#include "io/csv_table.h"
#include "report/plot.h"

namespace hydroservo {

/// The figure a table calls for, by its columns: time responses for t_s and position_m, a Bode
/// diagram for frequency_rad_s; nullopt for a table of another kind.
std::optional<Figure> FigureForTable(const CsvTable& table, const std::string& name);

}  // namespace hydroservo
