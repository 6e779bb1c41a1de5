"""ament_python build of lc_common (colcon build inside a ROS 2 workspace).

The repository root's pyproject.toml installs the same package with plain pip.
"""
from setuptools import setup

package_name = "lc_common"

setup(
    name=package_name,
    version="0.1.0",
    packages=[package_name, package_name + ".contract"],
    package_data={package_name: ["dds/*.xml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),

    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="lc_highway maintainers",
    maintainer_email="maintainers@lc-highway.invalid",
    description="Shared plumbing of the lc_* nodes: validated parameters, object clouds, node base, Fast DDS loopback profile.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            
        ],
    },
)
