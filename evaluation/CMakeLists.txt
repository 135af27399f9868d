# evaluation libraries
