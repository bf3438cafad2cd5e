from setuptools import find_packages, setup

PACKAGE = "wbc_controller"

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
    description='Whole-body impedance controller: ROS-free control library (Ch. 3-6 of the thesis) and the controller node.',
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "recorder = wbc_controller.recorder_node:main",
            "analyze_bag = wbc_controller.analyze_bag:main",
            "controller_node = wbc_controller.controller_node:main",
        ]
    },
)
