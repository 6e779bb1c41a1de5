"""ament_python build of lc_sweep (colcon build inside a ROS 2 workspace).

The repository root's pyproject.toml installs the same package with plain pip.
"""
from setuptools import setup

package_name = "lc_sweep"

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
    description="Scenario sweeps: families, one row per run, failures by kind, the Ray runner, the search, statistics, plots.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "lc_sweep = lc_sweep.cli:main"
        ],
    },
)
