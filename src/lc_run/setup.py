"""ament_python build of lc_run (colcon build inside a ROS 2 workspace).

The repository root's pyproject.toml installs the same package with plain pip.
"""
from setuptools import setup

package_name = "lc_run"

setup(
    name=package_name,
    version="0.1.0",
    packages=[package_name],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="lc_highway maintainers",
    maintainer_email="maintainers@lc-highway.invalid",
    description="Running the lc_* system: scenario to node parameters, topology, process control, run_highway, the headless engine, run_stack, drive, replay and --through.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "run_highway = lc_run.highway:main",
            "run_headless = lc_run.headless:main",
            "run_stack = lc_run.stack:main",
            "lc_drive = lc_run.drive:main"
        ],
    },
)
