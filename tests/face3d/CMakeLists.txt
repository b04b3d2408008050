ft_add_gtest(test_candide_model SOURCES test_candide_model.cpp LABELS face3d)
