#include "formsim/app/export_model.hpp"

#include <stdexcept>

#include "formsim/app/data_dir.hpp"
#include "formsim/io/atomic_file.hpp"
#include "formsim/app/plant_factory.hpp"
#include "formsim/mujoco/dynamic_plant.hpp"
#include "formsim/mujoco/mj_model.hpp"
#include "formsim/mujoco/mjcf_import.hpp"
#include "formsim/model/scene_xml.hpp"

namespace formsim {

void ExportModel(const Scenario& scenario, const std::string& out_path) {
  try {
    scenario.Validate();
    // The same scene the dynamic plant simulates: free bodies at the initial positions.
    const DynamicPlantConfig config = DynamicPlantConfigFor(scenario, DataDir() + "/models");
    const SceneOptions options = SceneOptionsFor(scenario, config);
    const std::string xml = config.mjcf ? BuildMjcfSceneXml(*config.mjcf, options,
                                                            config.motor_time_constant_s)
                                        : BuildSceneXml(config.airframe, options);
    const int n = static_cast<int>(scenario.vehicles.size());
    try {
      CompileMjcf(xml);  // what we write must load in MuJoCo, without warnings
    } catch (const std::exception& e) {
      if (n <= kMaxDynamicVehiclesWithCollisions) throw;
      // MuJoCo 2.2 sizes one model's constraint buffers for the whole team.
      throw std::runtime_error(std::string(e.what()) + " (one model of the team's " + std::to_string(n) +
                               " vehicles; the dynamic plant flies a team this large as several "
                               "models of 4, which export-model does not write)");
    }
    WriteFileAtomically(out_path, xml);  // "<out>.partial", then rename
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("export-model: ") + e.what());
  }
}

}  // namespace formsim
