<?xml version="1.0"?>
<!-- FacemarkKazemi training settings used by bench/peers/peers.sh: dlib's defaults for
     its shape_predictor trainer (Kazemi and Sullivan 2014: 10 levels x 500 trees of
     depth 4, learning rate 0.1, 400 pixels, 20 candidate splits, lambda 0.1) except
     oversampling 10 instead of 20, to halve training time on a 2-core machine. -->
<opencv_storage>
<cascade_depth>10</cascade_depth>
<tree_depth>4</tree_depth>
<num_trees_per_cascade_level>500</num_trees_per_cascade_level>
<learning_rate>0.1</learning_rate>
<oversampling_amount>10</oversampling_amount>
<num_test_coordinates>400</num_test_coordinates>
<lambda>0.1</lambda>
<num_test_splits>20</num_test_splits>
</opencv_storage>
