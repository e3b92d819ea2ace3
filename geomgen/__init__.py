"""geomgen: parameter sets for planting mechanisms, pick-up devices and seed meters
turned into parts (STL, DXF), a USD assembly and a report.

Data flows one way: ``params`` -> ``mechanisms`` (kinematics, part list, poses)
-> ``profiles`` (2D) -> ``parts`` (solids) -> ``export`` (files).  Only
``export`` and ``cli`` touch the file system.
"""

__version__ = "0.1.0"
