# SPDX-License-Identifier: Apache-2.0
"""ROS-free model core: the seed's LuGre-extended virtual-link model of the 215B + hydraulics.

numpy / scipy / numba only; nothing here imports rclpy. The public names are imported lazily,
so that light users (the scenario player reading a scenario file) do not pay numba's import.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ._numba_cache import configure as _configure_numba_cache

_configure_numba_cache()

if TYPE_CHECKING:
    from .errors import ModelDivergence
    from .machine import Machine, load_machine
    from .machine_file import MachineFileError, load_machine_params
    from .params import GROUND_MODELS, MachineParams

_LAZY = {'ModelDivergence': 'errors', 'Machine': 'machine', 'load_machine': 'machine',
         'MachineFileError': 'machine_file', 'load_machine_params': 'machine_file',
         'GROUND_MODELS': 'params', 'MachineParams': 'params'}

__all__ = ['GROUND_MODELS', 'Machine', 'MachineFileError', 'MachineParams', 'ModelDivergence',
           'load_machine', 'load_machine_params']


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(f'.{_LAZY[name]}', __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f'module {__name__!r} has no attribute {name!r}')
