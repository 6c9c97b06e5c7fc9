# Ground-truth navigation: the Navigator is given the room's true reachable grid.
_target_: hiprl.controllers.navigator.NavigationConfig
mode: gt
