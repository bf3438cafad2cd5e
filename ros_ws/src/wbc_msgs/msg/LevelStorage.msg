# Storage function of one hierarchy level (thesis eq. 5.64) or of the mobile base impedance (5.21).
string name                 # level name, e.g. "task_execution" or "mobile_base"
float64 storage             # S_i = T_i + V_i [J]
float64 storage_rate        # dS_i/dt [W]
float64 kinetic             # kinetic part T_i = 1/2 v_i^T Lambda_i v_i [J]
float64 potential           # potential part V_i (sum of the level's task potentials) [J]
