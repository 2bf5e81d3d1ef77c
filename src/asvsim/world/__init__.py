"""asvsim.world: scene geometry, example environments, procedural port channels, traffic, collisions.

Modules (world NED frame, x north, y east, z down, metres; see each module's docstring):
    scene         SemanticClass, TriangleMesh, SceneObject, Bathymetry, Scene (static_mesh,
                  water_mesh, depth_at, free_water, geometry_hash), hull_footprint, hull_mesh, extrude
    pcg           PortParams, generate_port -> PortChannel (goal(k), start_pose_n, scene, summary)
    environments  build_world([world] table), load_world("lake" | "port" | "canal" | "pcg_port" | path),
                  list_scenarios, scenario_path, read_scenario_file
    traffic       TrafficConfig, TrafficObject (pose_at(t), footprint_at(t)), spawn_traffic
    collision     Contact, StaticCollider, footprint_contact, grounding_contact
The `Simulator` that steps vessels in a world is `asvsim.sim.Simulator`.
"""
