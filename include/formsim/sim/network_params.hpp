#pragma once
/// @file
/// Scenario keys under `network:` (issue 17): the table of core/network.hpp's NetworkParams.
/// Reading and writing the block (io/scenario_loader, io/scenario_writer), `--set network.KEY=...`,
/// the allowed-key list and Scenario::Validate all loop over this table. A scenario without the
/// block flies the perfect network (today's arithmetic, to the bit).

#include "formsim/core/network.hpp"
#include "formsim/sim/param_table.hpp"

namespace formsim {

/// The keys of the `network:` block, in the order the resolved scenario writes them.
const ParamTable<NetworkParams>& NetworkParamTable();

}  // namespace formsim
