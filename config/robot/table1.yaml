# The WMR's parameters, Table 1 of the paper (SI units). Every key is required.
b_m: 0.105          # driving wheel to the symmetry axis
r_m: 0.025          # driving wheel radius
d_m: 0.01           # geometric centre to mass centre
m_c_kg: 16.9        # body without the driving wheels
m_w_kg: 0.3         # each driving wheel with its motor
I_c_kg_m2: 0.2081   # body about the vertical axis through the mass centre
I_w_kg_m2: 3.75e-4  # each wheel with motor about the wheel axis
I_m_kg_m2: 4.96e-4  # each wheel with motor about a wheel diameter
