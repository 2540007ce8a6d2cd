LASF not really
