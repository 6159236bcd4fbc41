# SPDX-License-Identifier: Apache-2.0
"""ROS-free model core: the seed's LuGre-extended virtual-link model of the 215B + hydraulics.

numpy / scipy / numba only; nothing here imports rclpy.
"""

from __future__ import annotations

from ._numba_cache import configure as _configure_numba_cache

_configure_numba_cache()

from .errors import ModelDivergence  # noqa: E402
from .machine import Machine, load_machine  # noqa: E402
from .machine_file import MachineFileError, load_machine_params  # noqa: E402
from .params import GROUND_MODELS, MachineParams  # noqa: E402

__all__ = ['GROUND_MODELS', 'Machine', 'MachineFileError', 'MachineParams', 'ModelDivergence',
           'load_machine', 'load_machine_params']
