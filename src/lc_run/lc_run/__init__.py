"""Running the lc_* system: the one place a scenario becomes node parameters, the node topology, process
control, and every way of running it.

    config    scenario -> validated parameters, per-node overrides, launch.json (BadInput: exit 2)
    topology  the nodes, their modules, params files and topics
    process   child processes of a graph run, a free ROS domain per run
    highway   bringup/run_highway.py: the graph for one scenario
    headless  bringup/run_headless.py: the same system in one process, without DDS
    stack     bringup/run_stack.py: only the controllers, for a vehicle or another simulator
    drive     bringup/drive.py: a person at the page drives
    replay    bringup/replay_bag.py; through: its --through regression check
"""
