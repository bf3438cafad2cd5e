from setuptools import find_packages, setup

PACKAGE = "justin_sim"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={PACKAGE: ["models/*.xml", "models/**/*.xml", "py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=False,
    maintainer="WBC developers",
    maintainer_email="dev@wbc.invalid",
    description="MuJoCo simulation of a Rollin'-Justin-like wheeled humanoid: models, ROS-free simulator library and the simulator node.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["sim_node = justin_sim.sim_node:main"]},
)
