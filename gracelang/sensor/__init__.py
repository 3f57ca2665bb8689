"""A real sensor's data as the criteria's Context: a cloud or a depth image, moved into the world
frame, thinned, its supporting plane found and the target chosen (the counterpart of the
simulated cameras in `gracelang.sim.perception`)."""

from gracelang.io.clouds import SensorInputError
from gracelang.sensor.target import SensorInput, SensorScene, sensor_context, sensor_input

__all__ = ["SensorInput", "SensorInputError", "SensorScene", "sensor_context", "sensor_input"]
