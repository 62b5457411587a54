#include <exception>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"burrow: autonomy for hybrid aerial-ground robots in GPS-denied places"};
  app.require_subcommand(1);
  burrow::apps::Action action;
  burrow::apps::registerDemoCommand(app, action);
#ifdef BURROW_HAS_TERRAIN
  burrow::apps::registerTerrainCommand(app, action);
#endif
#ifdef BURROW_HAS_MESH
  burrow::apps::registerMeshCommand(app, action);
#endif
#ifdef BURROW_HAS_SIM
  burrow::apps::registerSimCommand(app, action);
  burrow::apps::registerMergeCommand(app, action);
#endif
#ifdef BURROW_HAS_ESTIMATION
  burrow::apps::registerEstimateCommand(app, action);
#endif
#ifdef BURROW_HAS_SYSID
  burrow::apps::registerSysidCommand(app, action);
#endif
#ifdef BURROW_HAS_ROS
  burrow::apps::registerReplayCommand(app, action);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (!action) {
    std::cerr << app.help();
    return 2;
  }
  try {
    return action();
  } catch (const std::exception& e) {
    std::cerr << "burrow: error: " << e.what() << "\n";
    return 2;
  }
}
