import pathlib

import numpy as np
import pytest

URDF = pathlib.Path(__file__).parent / "data" / "go1.urdf"


@pytest.fixture(scope="session")
def urdf_path():
    return str(URDF)


@pytest.fixture(scope="session")
def model(urdf_path):
    from legctl import RobotModel

    return RobotModel.from_urdf(urdf_path)


@pytest.fixture()
def stand_q():
    return np.tile([0.0, 0.9, -1.8], 4)
