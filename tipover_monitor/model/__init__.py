# SPDX-License-Identifier: Apache-2.0
"""ROS-free model core: the seed's LuGre-extended virtual-link model of the 215B + hydraulics.

numpy / scipy / numba only; nothing here imports rclpy.
"""

from __future__ import annotations

from .errors import ModelDivergence
from .machine import Machine, load_machine
from .machine_file import MachineFileError, load_machine_params
from .params import GROUND_MODELS, MachineParams

__all__ = ['GROUND_MODELS', 'Machine', 'MachineFileError', 'MachineParams', 'ModelDivergence',
           'load_machine', 'load_machine_params']
