"""ament_python build of lc_web (colcon build inside a ROS 2 workspace).

The repository root's pyproject.toml installs the same package with plain pip.
"""
from setuptools import setup

package_name = "lc_web"

setup(
    name=package_name,
    version="0.1.0",
    packages=[package_name],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/static", ["lc_web/static/index.html", "lc_web/static/drive.js"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="lc_highway maintainers",
    maintainer_email="maintainers@lc-highway.invalid",
    description="The driver's page: a person steers in the browser (bringup/drive.py), the same view on a bag (bringup/view.py).",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "lc_web_node = lc_web.node:main"
        ],
    },
)
