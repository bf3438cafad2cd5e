from setuptools import find_packages, setup

PACKAGE = "task_planner"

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
    description='Chapter 7 task parameterizations from YAML, execution and storage-function supervision, and the planner node.',
    license="Apache-2.0",
    entry_points={"console_scripts": ["planner_node = task_planner.planner_node:main"]},
)
