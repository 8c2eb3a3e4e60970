#pragma once
// Figures for the CSV files hydroservo writes: signals (simulate, experiment) and Bode data
// (analyze --bode, identify).

#include <optional>
#include <string>

#include "report/plot.h"

namespace hydroservo {

/// The figure a CSV file calls for, by its header: time responses for t_s and position_m, a Bode
/// diagram for frequency_rad_s; nullopt for a table of another kind or without rows (identify's
/// Bode file of a time-domain fit, which has no measured lines). The file is read a row at a
/// time and only the columns the figure draws are kept, as numbers (a field that is not one is a
/// gap), each plot's lines thinned to what its pixels show (ThinToPixels) as it is made: a
/// signals.csv of 10 million rows holds 8 bytes per row and column drawn, not its text.
/// @throws CsvError as CsvRowReader for a missing or empty file or a row with the wrong number of
///         fields.
std::optional<Figure> FigureForCsvFile(const std::string& path, const std::string& name);

}  // namespace hydroservo
